"""Ctrl-C stops long runs from Python within 0.5 s with KeyboardInterrupt
(docs/reliability.md#signals)."""

import os
import signal
import subprocess
import time

import pytest

import cfsr


@pytest.fixture(autouse=True)
def ctrl_c_raises_keyboard_interrupt():
    """Python's own SIGINT handler, as in a terminal session. A process started with SIGINT
    ignored (a background job of a non-interactive shell) keeps it ignored and never
    raises KeyboardInterrupt: these tests are about Ctrl-C, not about that inherited state."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def stopped_within(call, delay_s=0.3):
    """Runs `call` while another process sends SIGINT to this one after `delay_s` (as Ctrl-C
    does, whatever holds the GIL); returns the time from the signal to KeyboardInterrupt (an
    upper bound: the sender's start-up delays the signal)."""
    start = time.monotonic()
    sender = subprocess.Popen(["sh", "-c", f"sleep {delay_s}; kill -INT {os.getpid()}"])
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        sender.wait()
    return time.monotonic() - (start + delay_s)


def long_scenario():
    """The default scenario flown for 10^4 s (minutes of work)."""
    return cfsr.default_scenario().replace("duration = 150.0", "duration = 10000.0")


def test_ctrl_c_stops_simulator_run():
    sim = cfsr.Simulator(cfsr.Robot.default(), dt=0.01)
    for control in [None, lambda t, q, v: [0.0] * 13]:
        assert stopped_within(lambda: sim.run(1e7, control=control, record_every=10**6)) < 0.5


def test_ctrl_c_stops_run_scenario(tmp_path):
    text = long_scenario()
    assert stopped_within(lambda: cfsr.run_scenario(text)) < 0.5
    log = tmp_path / "run.mcap"
    # Its estimated log (10^5 samples) is over the 2 GB limit: allowed explicitly.
    assert stopped_within(lambda: cfsr.run_scenario(text, mcap=str(log), allow_large=True)) < 0.5
    assert log.stat().st_size > 0, "the log is finished and renamed into place"
