"""Watching the compiled loop: the progress line of a long run and Ctrl-C during numba's first compilation
(simulation.py uses both)."""

from __future__ import annotations

import signal
import sys
import threading
import time
from contextlib import contextmanager

NS_PER_STEP = 800  # about what one RK4 step costs (make bench): the progress display's estimate


def _progress(n_steps: int, done, stream=sys.stderr) -> None:
    """Elapsed time every second while a long run integrates (the compiled loop releases the GIL)."""
    est, t0 = n_steps * NS_PER_STEP * 1e-9, time.perf_counter()
    while not done.wait(1.0):
        stream.write(f"\r[run] {time.perf_counter() - t0:5.1f} s of about {est:.0f} s ({n_steps:,} RK4 steps)")
        stream.flush()
    stream.write("\n")


@contextmanager
def interruptible_compilation(*dispatchers):
    """Let Ctrl-C stop the process while numba compiles ``dispatchers`` for the first time (none given:
    while the block runs, for a process that only compiles, as warm()'s: running/batch.py).

    Measured: a SIGINT during compilation lands in LLVM's ctypes callbacks, which print "Exception
    ignored" and swallow the KeyboardInterrupt, and the run goes on to the end.  So while any of the
    dispatchers has no compiled signature yet, SIGINT takes the system's default action (the process
    ends at once).  Nothing of ours is open for writing then, and numba writes its cache files under
    temporary names.  Only the main thread can change a signal's handler; elsewhere this does nothing,
    as where SIGINT is ignored (a background job) or handled by someone else.
    """
    if (dispatchers and all(d.signatures for d in dispatchers)) or not _python_handles_sigint():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_DFL)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def interrupt_at_once() -> None:
    """SIGINT ends this process at once from now on (as in interruptible_compilation): for the processes
    that only compile (warm()'s pool)."""
    if _python_handles_sigint():
        signal.signal(signal.SIGINT, signal.SIG_DFL)


def _python_handles_sigint() -> bool:
    return (
        threading.current_thread() is threading.main_thread()
        and signal.getsignal(signal.SIGINT) is signal.default_int_handler
    )
