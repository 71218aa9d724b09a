"""`cfsr campaign` through its command line, read back with pyarrow (docs/campaigns.md):
the table pyarrow reads has one row per run in run order; a campaign killed by SIGKILL and
resumed holds every row exactly once, equal to an uninterrupted campaign; SIGINT finishes the
files; memory stays flat from 10^3 to 10^4 runs.

Run with CFSR_BIN pointing at the binary (scripts/test.sh uses target/release/cfsr).
"""

import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq

CFSR = os.environ.get("CFSR_BIN", "target/release/cfsr")
DATA = Path(__file__).parent / "data"
FIXED = ["run", "seed", "status", "error", "success", "wall_s"]


def campaign_file(tmp: Path, runs: int, duration: float = 2.0) -> Path:
    """The tiny test campaign with `runs` runs of a `duration` s scenario, in `tmp`."""
    scenario = (DATA / "tiny.toml").read_text().replace("duration = 2.0", f"duration = {duration}")
    if duration < 1.5:
        scenario = scenario.replace("end_time = 1.5", f"end_time = {duration}").replace(
            "reach_end = 1.5", f"reach_end = {duration}"
        ).replace("reach_start = 0.5", "reach_start = 0.0")
    (tmp / "tiny.toml").write_text(scenario)
    text = (DATA / "tiny_campaign.toml").read_text().replace("runs = 8", f"runs = {runs}")
    path = tmp / "campaign.toml"
    path.write_text(text)
    return path


def deterministic(table) -> list:
    """The rows without the wall-time column (NaN written as a string so rows compare)."""
    rows = table.drop_columns(["wall_s"]).to_pylist()
    return [{k: ("nan" if isinstance(v, float) and v != v else v) for k, v in r.items()} for r in rows]


def test_pyarrow_reads_one_row_per_run_in_order(tmp_path):
    path = campaign_file(tmp_path, 12)
    out = tmp_path / "out"
    done = subprocess.run([CFSR, "campaign", path, "--out", out, "--workers", "2"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    table = pq.read_table(out / "runs.parquet")
    assert table.column_names[:6] == FIXED
    assert "robot.bodies.base.mass" in table.column_names and "base.start_attitude[3]" in table.column_names
    assert "final_ee_error_m" in table.column_names
    df = table.to_pandas()
    assert list(df["run"]) == list(range(12))
    assert set(df["status"]) <= {"ok", "diverged", "failed"}
    far = df["base.start_position[0]"] == 2.0e5
    assert (df.loc[far, "status"] == "diverged").all() and (df.loc[~far, "status"] == "ok").all()
    # success: ok and final_ee_error_m <= 0.5 (the file's condition), recomputed here.
    assert list(df["success"]) == list((df["status"] == "ok") & (df["final_ee_error_m"] <= 0.5))
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"] == 12 and summary["successes"] == int(df["success"].sum())
    assert summary["diverged"] == int(far.sum())
    ok = df.loc[df["status"] == "ok", "final_ee_error_m"]
    assert summary["metrics"]["final_ee_error_m"]["max"] == ok.max()
    assert abs(summary["metrics"]["final_ee_error_m"]["p50"] - ok.quantile(0.5)) < 1e-15
    html = (out / "report.html").read_text()
    assert "<svg" in html and "--materialize" in html and "<script" not in html


def test_a_fresh_campaign_replaces_the_rows_of_an_earlier_one_in_its_directory(tmp_path):
    out = tmp_path / "out"
    longer = campaign_file(tmp_path, 6)
    assert subprocess.run([CFSR, "campaign", longer, "--out", out, "--quiet"], capture_output=True).returncode == 0
    shorter = campaign_file(tmp_path, 3)
    done = subprocess.run([CFSR, "campaign", shorter, "--out", out, "--quiet"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    df = pq.read_table(out / "runs.parquet").to_pandas()
    assert list(df["run"]) == [0, 1, 2]
    assert json.loads((out / "summary.json").read_text())["runs"] == 3


def test_resume_after_sigkill_yields_every_row_exactly_once(tmp_path):
    path = campaign_file(tmp_path, 3000)
    reference = tmp_path / "reference"
    done = subprocess.run([CFSR, "campaign", path, "--out", reference, "--quiet"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    out = tmp_path / "killed"
    proc = subprocess.Popen([CFSR, "campaign", path, "--out", out, "--quiet", "--workers", "2"])
    parts = out / ".runs.parts"
    deadline = time.time() + 120
    # Kill it once at least one checkpoint exists (256 rows) and before it finished.
    while time.time() < deadline and not (parts.exists() and any(parts.glob("part-*.parquet"))):
        assert proc.poll() is None, "the campaign finished before a checkpoint: make it longer"
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (out / "runs.parquet").exists()
    done = subprocess.run([CFSR, "campaign", path, "--out", out, "--resume"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "already written" in done.stderr
    resumed = pq.read_table(out / "runs.parquet")
    assert resumed.column("run").to_pylist() == list(range(3000))
    assert deterministic(resumed) == deterministic(pq.read_table(reference / "runs.parquet"))
    assert not parts.exists()


def test_sigint_finishes_the_files(tmp_path):
    path = campaign_file(tmp_path, 100_000)
    out = tmp_path / "out"
    proc = subprocess.Popen([CFSR, "campaign", path, "--out", out, "--workers", "2"], stderr=subprocess.PIPE, text=True)
    time.sleep(2.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted by SIGINT" in err and "--resume" in err
    table = pq.read_table(out / "runs.parquet")
    n = table.num_rows
    assert 0 < n < 100_000
    assert sorted(table.column("run").to_pylist()) == table.column("run").to_pylist()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"] == n and summary["interrupted"] is True


def peak_rss_kib(args: list) -> int:
    """Peak resident memory (KiB) of `cfsr args`, run in a fresh Python child process."""
    probe = (
        "import resource, subprocess, sys\n"
        "r = subprocess.run(sys.argv[1:], capture_output=True)\n"
        "assert r.returncode == 0, r.stderr\n"
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
    )
    done = subprocess.run([sys.executable, "-c", probe, CFSR, *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return int(done.stdout)


def test_memory_stays_flat_in_runs(tmp_path):
    small, large = tmp_path / "small", tmp_path / "large"
    small.mkdir()
    large.mkdir()
    # Runs of 0.1 s (two steps): the campaign machinery dominates.
    a = peak_rss_kib(["campaign", campaign_file(small, 1_000, 0.1), "--out", small / "out", "--quiet"])
    b = peak_rss_kib(["campaign", campaign_file(large, 10_000, 0.1), "--out", large / "out", "--quiet"])
    assert pq.read_metadata(large / "out" / "runs.parquet").num_rows == 10_000
    # Rows are streamed; only the statistics keep 8 bytes per run and numeric column (~45
    # columns: 3.6 MB for 10^4 runs). Holding the rows themselves would cost far more.
    assert b - a < 8 * 1024, f"peak RSS {a} KiB for 10^3 runs, {b} KiB for 10^4"


def long_campaign(tmp: Path, runs: int, duration: float) -> Path:
    """A campaign of `runs` runs of the tiny scenario flown for `duration` s (0.05 s steps)."""
    scenario = (DATA / "tiny.toml").read_text().replace("duration = 2.0", f"duration = {duration}")
    (tmp / "long.toml").write_text(scenario.replace("log_every = 10", "log_every = 10000"))
    text = (DATA / "tiny_campaign.toml").read_text().replace("runs = 8", f"runs = {runs}")
    path = tmp / "long_campaign.toml"
    path.write_text(text.replace('scenario = "tiny.toml"', 'scenario = "long.toml"'))
    return path


def wait_for_lock(out: Path, timeout: float = 30.0) -> str:
    """The lock file's text once a writer has taken it."""
    lock = out / ".cfsr-campaign.lock"
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if lock.exists() and lock.read_text().startswith("pid "):
            return lock.read_text()
        time.sleep(0.05)
    raise AssertionError("no campaign took the lock")


def test_a_second_campaign_into_a_locked_directory_is_refused_and_sigterm_stops_a_long_run(tmp_path):
    # Runs of 9 * 10^6 steps (tens of seconds each): SIGTERM must reach the run in flight.
    path = long_campaign(tmp_path, 3, 450_000.0)
    out = tmp_path / "out"
    first = subprocess.Popen([CFSR, "campaign", path, "--out", out, "--workers", "1", "--quiet"], stderr=subprocess.PIPE, text=True)
    holder = wait_for_lock(out)
    assert holder == f"pid {first.pid}"
    other = campaign_file(tmp_path, 4)
    start = time.monotonic()
    second = subprocess.run([CFSR, "campaign", other, "--out", out, "--quiet"], capture_output=True, text=True, timeout=60)
    assert time.monotonic() - start < 5.0
    assert second.returncode == 1 and "is being written by another campaign" in second.stderr, second.stderr
    assert f"pid {first.pid}" in second.stderr
    time.sleep(1.0)
    assert first.poll() is None, "the first run should still be flying"
    start = time.monotonic()
    first.send_signal(signal.SIGTERM)
    _, err = first.communicate(timeout=60)
    assert time.monotonic() - start < 3.0, "SIGTERM waited for the run in flight"
    assert first.returncode == 143, err
    assert json.loads((out / "summary.json").read_text())["ok"] == 0  # the long run in flight is not written
    # The lock died with its holder: the next campaign takes the directory over.
    done = subprocess.run([CFSR, "campaign", other, "--out", out, "--quiet"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr


def test_out_of_range_workers_are_usage_errors(tmp_path):
    path = campaign_file(tmp_path, 2)
    for workers in ["0", "4097", "18446744073709551615", "99999999999999999999999"]:
        done = subprocess.run([CFSR, "campaign", path, "--out", tmp_path / "w", "--workers", workers], capture_output=True, text=True)
        assert done.returncode == 2, (workers, done.stderr)
        assert "--workers" in done.stderr and "panicked" not in done.stderr, done.stderr
