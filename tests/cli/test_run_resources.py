"""What a run needs from its machine, against the built binary (docs/reliability.md): output
directories checked before the run, a disk that fills while the MCAP log is written, and
memory that does not grow with the number of steps."""

import re
import shutil
import subprocess
import time

import pytest

from conftest import BIN, run, short_scenario

# A run of 10^6 steps (20000 s at dt = 0.02 s): about a minute of flight, so an output error
# found only after the run would not be found within the few seconds the tests allow.
LONG_DURATION_S = 20000.0


def long_scenario(tmp, mcap=None):
    """The default scenario flown for LONG_DURATION_S (its log at `mcap` if given), as a file in
    `tmp`."""
    text = short_scenario(LONG_DURATION_S)
    if mcap is not None:
        assert text.endswith("[output]\n")
        text += f'mcap = "{mcap}"\n'
    path = tmp / "long.toml"
    path.write_text(text)
    return path


RUN_OUTPUTS = [
    ("--mcap", "run.mcap"),
    ("--summary", "summary.json"),
    ("--plot", "run.svg"),
    ("--series", "run.parquet"),
    ("--series", "run.csv"),
    ("--gif", "run.gif"),
]


@pytest.mark.parametrize("option,name", RUN_OUTPUTS)
def test_a_run_output_in_a_missing_directory_fails_before_the_run(tmp_path, option, name):
    scenario = long_scenario(tmp_path)
    missing = tmp_path / "missing" / name
    args = ["run", "--quiet", str(scenario), "--mcap", str(tmp_path / "ok.mcap")]
    args = args[:-2] if option == "--mcap" else args
    started = time.monotonic()
    p = run([*args, option, str(missing)], timeout=20)
    elapsed = time.monotonic() - started
    assert p.returncode == 1, (p.returncode, p.stderr)
    assert elapsed < 5.0, f"refused after {elapsed:.1f} s"
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"cfsr: {option}: "), p.stderr
    assert str(missing) in lines[0] and "No such file or directory" in lines[0], p.stderr
    assert not (tmp_path / "ok.mcap").exists() and not (tmp_path / ".ok.mcap.partial").exists()


def test_the_scenario_log_in_a_missing_directory_fails_before_the_run(tmp_path):
    scenario = long_scenario(tmp_path, mcap="logs/run.mcap")
    started = time.monotonic()
    p = run(["run", "--quiet", str(scenario)], timeout=20)
    assert p.returncode == 1 and time.monotonic() - started < 5.0, p.stderr
    assert "output.mcap" in p.stderr and str(tmp_path / "logs" / "run.mcap") in p.stderr, p.stderr


@pytest.mark.parametrize("option,name", [("--plot", "modes.svg"), ("--json", "modes.json")])
def test_a_compare_modes_output_in_a_missing_directory_fails_before_the_runs(tmp_path, option, name):
    scenario = long_scenario(tmp_path)
    missing = tmp_path / "missing" / name
    args = ["compare-modes", "--quiet", str(scenario), option, str(missing)]
    args += [] if option == "--plot" else ["--plot", str(tmp_path / "ok.svg")]
    started = time.monotonic()
    p = run(args, timeout=20)
    assert p.returncode == 1 and time.monotonic() - started < 5.0, p.stderr
    assert f"{option}: " in p.stderr and str(missing) in p.stderr and "No such file" in p.stderr, p.stderr


def small_disk_available():
    """Whether `unshare -rm` may mount a private tmpfs here (a full disk without root)."""
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(["unshare", "-rm", "sh", "-c", "mount -t tmpfs -o size=64k tmpfs /mnt"],
                           capture_output=True, timeout=30)
    return probe.returncode == 0


needs_small_disk = pytest.mark.skipif(not small_disk_available(), reason="cannot mount a private tmpfs (unshare -rm)")


def on_small_disk(disk, size_kib, args, fill=False):
    """Runs the binary with `args` with a tmpfs of `size_kib` KiB mounted on `disk` (filled up
    first if `fill`) in a private mount namespace; returns the CompletedProcess, whose stdout
    ends with the names left on the disk after the run."""
    disk.mkdir()
    script = (
        'disk="$1"; shift; mount -t tmpfs -o "size=$SIZE" tmpfs "$disk" || exit 99\n'
        'if [ -n "$FILL" ]; then cat /dev/zero > "$disk/fill" 2>/dev/null; fi\n'
        '"$@" > "$disk.stdout"; rc=$?\n'
        'echo "left:"; ls -A "$disk"; exit $rc\n'
    )
    env = {"PATH": "/usr/bin:/bin", "SIZE": f"{size_kib}k", "FILL": "1" if fill else ""}
    p = subprocess.run(["unshare", "-rm", "sh", "-c", script, "sh", str(disk), BIN, *args],
                       capture_output=True, text=True, timeout=300, env=env)
    assert p.returncode != 99, p.stderr
    return p


@needs_small_disk
def test_a_disk_that_fills_during_the_mcap_log_names_the_log_and_the_os_error(tmp_path):
    """The capture-detumble scenario, every step logged: its log outgrows a 96 KiB disk while
    the run goes on (the zstd chunks written at each flush)."""
    text = run(["scenario", "capture-detumble"], check=True).stdout
    text = re.sub(r"^duration = .*$", "duration = 20.0", text, flags=re.M)
    text = re.sub(r"^log_every = .*$", "log_every = 1", text, flags=re.M)
    assert "duration = 20.0\n" in text and "log_every = 1\n" in text
    scenario = tmp_path / "capture.toml"
    scenario.write_text(text)
    log = tmp_path / "disk" / "capture.mcap"
    p = on_small_disk(tmp_path / "disk", 96, ["run", "--quiet", str(scenario), "--mcap", str(log)])
    assert p.returncode == 1, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "panicked" not in p.stderr, p.stderr
    assert str(log) in lines[0] and "No space left on device (os error 28)" in lines[0], p.stderr
    assert p.stdout.split("left:")[1].split() == [], "the unfinished log is removed: " + p.stdout


FILE_OUTPUTS = [
    ("--summary", "summary.json"), ("--plot", "run.svg"), ("--series", "run.parquet"), ("--series", "run.csv"),
    ("--gif", "run.gif")]


def run_on_full_disk(tmp_path, option, name):
    """A short run writing `option` to a full disk; returns the CompletedProcess and the path."""
    scenario = tmp_path / "s.toml"
    scenario.write_text(short_scenario(1.0))
    out = tmp_path / "disk" / name
    args = ["run", "--quiet", str(scenario), "--mcap", str(tmp_path / "ok.mcap"), option, str(out)]
    return on_small_disk(tmp_path / "disk", 64, args, fill=True), out


@needs_small_disk
@pytest.mark.parametrize("option,name", FILE_OUTPUTS)
def test_an_output_on_a_full_disk_names_the_option_its_path_and_the_os_error(tmp_path, option, name):
    p, out = run_on_full_disk(tmp_path, option, name)
    assert p.returncode == 1, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "panicked" not in p.stderr, p.stderr
    assert lines[0].startswith(f"cfsr: {option}: ") and str(out) in lines[0], p.stderr
    assert "No space left on device (os error 28)" in lines[0], p.stderr


@needs_small_disk
def test_a_parquet_series_that_failed_on_a_full_disk_leaves_no_temporary_file(tmp_path):
    """The Parquet footer cannot be written: `.run.parquet.partial` is removed as well."""
    p, _ = run_on_full_disk(tmp_path, "--series", "run.parquet")
    assert p.returncode == 1, (p.returncode, p.stderr)
    assert p.stdout.split("left:")[1].split() == ["fill"], p.stdout


def peak_rss_kib(args):
    """Peak resident memory (KiB) of one run of the binary with `args`: its VmHWM, read every
    10 ms while it runs (getrusage would count the memory of the Python process it was forked
    from, about 10 MB, as that of the run)."""
    p = subprocess.Popen([BIN, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    peak = 0
    while p.poll() is None:
        try:
            with open(f"/proc/{p.pid}/status") as f:
                hwm = [line.split()[1] for line in f if line.startswith("VmHWM:")]
            peak = max([peak, *map(int, hwm)])
        except OSError:  # the process has just exited
            pass
        time.sleep(0.01)
    assert p.wait() == 0, p.stderr.read()
    assert peak > 0, "no VmHWM read"
    return peak


def test_memory_does_not_grow_with_the_steps_when_nothing_keeps_them(tmp_path):
    """The whole default scenario (150 s) in 15,000 and in 150,000 steps (dt = 10 ms and 1 ms),
    one log sample a million steps: the finer run takes less than 1 MB more (a per-step series
    of 32 bytes would add 4.3 MB)."""
    rss = {}
    for steps, dt in [(15_000, "0.01"), (150_000, "0.001")]:
        scenario = tmp_path / f"s{steps}.toml"
        text = short_scenario(150.0).replace("dt = 0.02", f"dt = {dt}")
        text = text.replace("log_every = 5", "log_every = 1000000")
        assert f"dt = {dt}\n" in text and "log_every = 1000000\n" in text
        scenario.write_text(text)
        rss[steps] = peak_rss_kib(["run", "--quiet", str(scenario), "--mcap", str(tmp_path / f"s{steps}.mcap"),
                                   "--summary", str(tmp_path / f"s{steps}.json")])
    growth_kib = rss[150_000] - rss[15_000]
    assert growth_kib < 1000, f"peak RSS {rss} KiB: {growth_kib} KiB more for 135,000 more steps"
