"""Shared fixtures: configs composed with Hydra's compose API (GlobalHydra cleared around each use, in
replication.compose)."""

from __future__ import annotations

import signal
import subprocess
import time

import pytest

from replication.engine.params import RunParams
from replication.running.compose import compose_all


def pytest_configure(config):
    """Ctrl-C as an interactive shell gives it, whoever started the tests: a shell that starts a command in
    the background (``make test-all &``, nohup) sets SIGINT to ignored, which every process started from it
    inherits, so the interrupt tests' Ctrl-C would reach processes that ignore it.  A handler (unlike
    "ignored") is reset to the default action in the processes the tests start, where Python installs its
    own (KeyboardInterrupt) as it does in a terminal."""
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def pytest_sessionstart(session):
    """With pytest-xdist's workers (make test, make test-all): the closed loop is compiled here, once, before
    the workers start (xdist starts them after this hook), and they load it from the cache; otherwise each
    worker would compile it at its first run (the same minute of CPU, twice, on the same cores)."""
    if getattr(session.config, "workerinput", None) is None and session.config.getoption("numprocesses", None):
        from replication.running.batch import warm

        warm()


@pytest.fixture
def compose_cfg():
    """compose_cfg(*overrides) -> DictConfig of conf/config.yaml with the overrides applied."""
    return lambda *overrides: compose_all([list(overrides)])[0]


@pytest.fixture
def params_of(compose_cfg):
    """params_of(*overrides) -> validated RunParams."""
    return lambda *o: RunParams.from_cfg(compose_cfg(*o))


def _ctrl_c(p: subprocess.Popen, timeout: float, what: str) -> float:
    """Send Ctrl-C (SIGINT) to ``p`` and wait for it to end; fail naming ``what`` if it is still running after
    ``timeout`` [s] (the process is killed). Returns the seconds it took to stop."""
    t0 = time.time()
    p.send_signal(signal.SIGINT)
    try:
        p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        pytest.fail(f"Ctrl-C {what} did not stop it within {timeout:g} s")
    return time.time() - t0


@pytest.fixture
def ctrl_c():
    """_ctrl_c: interrupt a subprocess and fail if it does not stop in time."""
    return _ctrl_c
