"""SIGINT, SIGTERM and SIGKILL during `cfsr run`: the log is finished (or recoverable), read
back with the Python `mcap` package (docs/reliability.md#signals)."""

import os
import re
import signal
import subprocess
import threading
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader

from conftest import BIN, short_scenario

DOCS = Path(__file__).resolve().parents[2] / "docs" / "reliability.md"


def recover_function():
    """The `recover` snippet of docs/reliability.md, executed."""
    text = DOCS.read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    scope = {}
    exec(compile(code, str(DOCS), "exec"), scope)
    return scope["recover"]


class Run:
    """`cfsr run` of a long scenario in `tmp`, its progress (wall time, t) read from stderr."""

    def __init__(self, tmp):
        self.scenario = tmp / "long.toml"
        self.scenario.write_text(short_scenario(3000.0))
        self.mcap = tmp / "run.mcap"
        self.progress = []
        self.stderr = b""
        self.process = subprocess.Popen(
            [BIN, "run", str(self.scenario), "--mcap", str(self.mcap)], stdout=subprocess.PIPE, stderr=subprocess.PIPE
        )
        self.reader = threading.Thread(target=self.read, daemon=True)
        self.reader.start()

    def read(self):
        """Collects stderr, noting the simulated time of each progress redraw."""
        while chunk := os.read(self.process.stderr.fileno(), 4096):
            self.stderr += chunk
            for t in re.findall(rb"t = ([0-9.]+) s", chunk):
                self.progress.append((time.monotonic(), float(t)))

    def stop(self, sig, after_s):
        """Sends `sig` once the run has flown for `after_s` s; returns the exit status."""
        deadline = time.monotonic() + 60
        while not self.progress and time.monotonic() < deadline:
            time.sleep(0.01)
        assert self.progress, "the run never reported progress"
        time.sleep(after_s)
        self.sent = time.monotonic()
        self.process.send_signal(sig)
        code = self.process.wait(timeout=60)
        self.reader.join(timeout=10)
        return code


# Log time of t = 0: the default `[orbit] epoch`, 2026-01-01T00:00:00Z (20 454 days after 1970).
EPOCH_NS = 20_454 * 86_400 * 10**9


def sim_time(log_time_ns):
    """Simulation time (s) of a log time (ns since 1970)."""
    assert log_time_ns >= EPOCH_NS, log_time_ns
    return (log_time_ns - EPOCH_NS) / 1e9


def log_times(path):
    """Log times (ns) of every message, through the summary and index."""
    with open(path, "rb") as f:
        return [m.log_time for _, _, m in make_reader(f).iter_messages(log_time_order=False)]


@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
@pytest.mark.parametrize("after_s", [0.0, 0.7, 2.0])
def test_sigint_and_sigterm_finish_the_log(tmp_path, sig, code, after_s):
    run = Run(tmp_path)
    assert run.stop(sig, after_s) == code, run.stderr
    assert b"interrupted by SIG" in run.stderr and b"panicked" not in run.stderr, run.stderr
    times = log_times(run.mcap)
    assert times, "the finished log holds the messages up to the signal"
    state = []
    with open(run.mcap, "rb") as f:
        state = [m.log_time for _, c, m in make_reader(f).iter_messages(topics=["/state"])]
    assert state == sorted(state) and len(set(state)) == len(state)
    # the last logged state is within a log interval (5 steps of 0.02 s) of the last progress
    last_progress_t = run.progress[-1][1]
    assert sim_time(state[-1]) >= last_progress_t - 0.1 - 1e-9
    assert not (tmp_path / ".run.mcap.partial").exists()


def test_after_sigkill_the_partial_log_is_recoverable(tmp_path):
    run = Run(tmp_path)
    run.stop(signal.SIGKILL, 2.5)
    partial = tmp_path / ".run.mcap.partial"
    assert partial.exists() and not run.mcap.exists()
    messages = recover_function()(partial)
    state = [t for topic, t, _ in messages if topic == "/state"]
    assert state and state == sorted(state)
    # everything the run had reached 1 s before the kill is in the file
    reached = [t for wall, t in run.progress if wall <= run.sent - 1.0]
    assert reached, run.progress
    assert sim_time(state[-1]) >= reached[-1] - 0.1 - 1e-9, (sim_time(state[-1]), reached[-1])
