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
    """Let Ctrl-C stop the process while numba compiles ``dispatchers`` for the first time.

    Measured: a SIGINT during compilation lands in LLVM's ctypes callbacks, which print "Exception
    ignored" and swallow the KeyboardInterrupt, and the run goes on to the end.  So while any of the
    dispatchers has no compiled signature yet, SIGINT takes the system's default action (the process
    ends at once).  Nothing of ours is open for writing then, and numba writes its cache files under
    temporary names.  Only the main thread can change a signal's handler; elsewhere this does nothing.
    """
    if (
        all(d.signatures for d in dispatchers)
        or threading.current_thread() is not threading.main_thread()
        or signal.getsignal(signal.SIGINT) is not signal.default_int_handler
    ):
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_DFL)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
