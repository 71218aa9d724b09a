"""Output errors, output path rules, run size limits and streaming `cfsr eval`, against the
built binary (docs/reliability.md)."""

import json
import os
import re
import subprocess
import sys
import time

import pytest

from conftest import BIN, run, short_scenario

STATE = {"q": [0, 0, 0, 0, 0, 0, 1] + [0.1] * 7, "v": [0.0] * 13, "tau": [0.0] * 13}


def writing_commands(tmp):
    """Every subcommand that prints to stdout, with its arguments and stdin."""
    scenario = tmp / "short.toml"
    scenario.write_text(short_scenario(0.5))
    states = json.dumps({"states": [STATE] * 300})
    return {
        "run": (["run", "--quiet", str(scenario), "--mcap", str(tmp / "r.mcap")], None),
        "compare-modes": (["compare-modes", "--quiet", str(scenario), "--plot", str(tmp / "c.svg")], None),
        "scenario": (["scenario"], None),
        "eval": (["eval"], states),
        "export-urdf": (["export-urdf"], None),
        "render": (["render", "--width", "64", "--height", "48", "-o", str(tmp / "r.png")], None),
        "figure4": (["figure4", "--panel-width", "32", "--panel-height", "24", "-o", str(tmp / "f.png")], None),
        "inspect": (["inspect"], None),
        "help": (["--help"], None),
    }


@pytest.mark.parametrize("name", [
    "run", "compare-modes", "scenario", "eval", "export-urdf", "render", "figure4", "inspect", "help"])
def test_a_closed_pipe_ends_quietly(tmp_path, name):
    """stdout whose reader is gone: exit status 141, nothing on stderr (no panic)."""
    args, stdin = writing_commands(tmp_path)[name]
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        p = subprocess.run([BIN, *args], input=stdin, stdout=write_end, stderr=subprocess.PIPE, text=True, timeout=300)
    finally:
        os.close(write_end)
    assert p.returncode == 141, (p.returncode, p.stderr)
    assert p.stderr == "", p.stderr


@pytest.mark.parametrize("name", [
    "run", "compare-modes", "scenario", "eval", "export-urdf", "render", "figure4", "inspect", "help"])
def test_a_full_disk_is_one_line_naming_the_output(tmp_path, name):
    """stdout on /dev/full: exit status 1 and one line on stderr naming standard output."""
    args, stdin = writing_commands(tmp_path)[name]
    with open("/dev/full", "w") as full:
        p = subprocess.run([BIN, *args], input=stdin, stdout=full, stderr=subprocess.PIPE, text=True, timeout=300)
    assert p.returncode == 1, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "standard output" in lines[0] and "No space left" in lines[0], p.stderr
    assert "panicked" not in p.stderr


@pytest.mark.parametrize("option", [["--mcap"], ["--summary"]])
def test_a_file_output_on_a_full_disk_is_an_error(tmp_path, option):
    """A log or summary that cannot be written fails with one line naming it, no panic."""
    scenario = tmp_path / "s.toml"
    scenario.write_text(short_scenario(0.2))
    args = ["run", "--quiet", str(scenario), "--mcap", str(tmp_path / "ok.mcap")]
    args = args[:-2] + option + ["/dev/full"] if option == ["--mcap"] else args + option + ["/dev/full"]
    p = run(args)
    assert p.returncode == 1 and "/dev/full" in p.stderr and "panicked" not in p.stderr, p.stderr


def scenario_dir(tmp, extra="", urdf=False):
    """A scenario file `case/s.toml` (0.2 s of flight) with `extra` in its [output] table."""
    case = tmp / "case"
    case.mkdir(parents=True)
    text = short_scenario(0.2, extra)
    if urdf:
        run(["export-urdf", "-o", str(case / "robot.urdf")], check=True)
        text = text.replace("[robot]\n", '[robot]\nurdf = "robot.urdf"\n', 1)
    (case / "s.toml").write_text(text)
    return case


def test_an_output_on_the_scenario_file_is_refused(tmp_path):
    case = scenario_dir(tmp_path)
    before = (case / "s.toml").read_bytes()
    for option in ["--mcap", "--summary"]:
        p = run(["run", "--quiet", str(case / "s.toml"), option, str(case / "s.toml")], cwd=tmp_path)
        assert p.returncode == 1 and "same file" in p.stderr, p.stderr
    assert (case / "s.toml").read_bytes() == before


def test_an_output_on_the_urdf_is_refused(tmp_path):
    case = scenario_dir(tmp_path, urdf=True)
    before = (case / "robot.urdf").read_bytes()
    p = run(["run", "--quiet", str(case / "s.toml"), "--mcap", str(case / "./robot.urdf")])
    assert p.returncode == 1 and "same file" in p.stderr and "robot.urdf" in p.stderr, p.stderr
    p = run(["export-urdf", "--urdf", str(case / "robot.urdf"), "-o", str(case / "robot.urdf")])
    assert p.returncode == 1 and "same file" in p.stderr, p.stderr
    assert (case / "robot.urdf").read_bytes() == before


def test_two_outputs_on_one_file_are_refused(tmp_path):
    case = scenario_dir(tmp_path)
    out = tmp_path / "x"
    p = run(["run", "--quiet", str(case / "s.toml"), "--mcap", str(out), "--summary", str(tmp_path / "." / "x")])
    assert p.returncode == 1 and "same file" in p.stderr, p.stderr
    assert not out.exists()


def test_scenario_paths_stay_in_the_scenario_directory(tmp_path):
    outside = tmp_path / "outside.mcap"
    for k, value in enumerate([str(outside), "../../outside.mcap"]):
        case = scenario_dir(tmp_path / str(k), f'mcap = "{value}"\n')
        p = run(["run", "--quiet", str(case / "s.toml")], cwd=tmp_path)
        assert p.returncode == 1 and "--allow-outside-paths" in p.stderr and "output.mcap" in p.stderr, p.stderr
        assert not outside.exists()
    p = run(["run", "--quiet", "--allow-outside-paths", str(case / "s.toml")], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert outside.exists()


def test_a_symlink_out_of_the_scenario_directory_is_refused(tmp_path):
    case = scenario_dir(tmp_path, 'mcap = "link.mcap"\n')
    victim = tmp_path / "victim"
    victim.write_text("keep me")
    (case / "link.mcap").symlink_to(victim)
    p = run(["run", "--quiet", str(case / "s.toml")])
    assert p.returncode == 1 and "link.mcap" in p.stderr, p.stderr
    p = run(["run", "--quiet", str(case / "s.toml"), "--mcap", str(case / "link.mcap")])
    assert p.returncode == 1 and "symbolic link" in p.stderr, p.stderr
    assert victim.read_text() == "keep me"


def test_relative_scenario_outputs_resolve_against_the_scenario_directory(tmp_path):
    case = scenario_dir(tmp_path, 'mcap = "log.mcap"\n')
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    p = run(["run", "--quiet", str(case / "s.toml")], cwd=elsewhere)
    assert p.returncode == 0, p.stderr
    assert (case / "log.mcap").stat().st_size > 0
    assert not (elsewhere / "log.mcap").exists()
    assert sorted(x.name for x in case.iterdir()) == ["log.mcap", "s.toml"], "no temporary file is left"


@pytest.mark.parametrize("key,value", [("dt", "1e-300"), ("dt", "5e-324"), ("duration", "1e9")])
def test_huge_step_counts_are_refused_quickly(tmp_path, key, value):
    text = short_scenario(1.0)
    old = "duration = 1.0" if key == "duration" else "dt = 0.02"
    case = tmp_path / "s.toml"
    case.write_text(text.replace(old, f"{key} = {value}"))
    start = time.monotonic()
    p = run(["run", "--quiet", str(case), "--mcap", str(tmp_path / "x.mcap")], timeout=60)
    assert time.monotonic() - start < 20
    assert p.returncode == 1 and "simulation." in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and len(p.stderr) < 300, "one short line: " + p.stderr
    assert not (tmp_path / "x.mcap").exists()


def test_the_log_size_limit_names_the_keys_and_the_flag(tmp_path):
    """5e6 steps are under the step limit, but logging each one is estimated over 2 GB."""
    text = short_scenario(100000.0).replace("log_every = 5", "log_every = 1")
    case = tmp_path / "s.toml"
    case.write_text(text)
    p = run(["run", "--quiet", str(case), "--mcap", str(tmp_path / "x.mcap")], timeout=60)
    assert p.returncode == 1 and "log_every" in p.stderr and "--allow-large" in p.stderr, p.stderr


def test_the_log_size_estimate_bounds_the_real_log(tmp_path):
    """The per-sample estimate behind the limit bounds a real log from above, within a factor 4."""
    big = tmp_path / "big.toml"
    big.write_text(short_scenario(100000.0).replace("log_every = 5", "log_every = 1"))
    p = run(["run", "--quiet", str(big), "--mcap", str(tmp_path / "x.mcap")], timeout=60)
    estimate_gb = float(re.search(r"estimated at ([0-9.]+) GB", p.stderr).group(1))
    estimate_per_sample = estimate_gb * 1e9 / (100000 / 0.02 + 2)
    case = tmp_path / "s.toml"
    case.write_text(short_scenario(20.0))
    mcap = tmp_path / "x.mcap"
    assert run(["run", "--quiet", str(case), "--mcap", str(mcap)]).returncode == 0
    real_per_sample = mcap.stat().st_size / (20 / 0.02 / 5 + 1)
    assert real_per_sample <= estimate_per_sample <= 4 * real_per_sample, (real_per_sample, estimate_per_sample)


def test_eval_non_finite_results_name_the_state(tmp_path):
    states = {"states": [STATE, dict(STATE, v=[1e200] * 13)]}
    p = run(["eval"], input=json.dumps(states))
    assert p.returncode == 1 and "state 1" in p.stderr, p.stderr
    p = run(["eval"], input=json.dumps({"states": [dict(STATE, v=[1e200] * 13)]}))
    assert p.returncode == 1 and "state 0" in p.stderr and p.stdout == "", p


def test_eval_streams_in_bounded_memory(tmp_path):
    """10^5 states (about 30 MB in, 300 MB out): peak RSS under 100 MB, every state answered."""
    states = tmp_path / "states.json"
    with open(states, "w") as f:
        f.write('{"states": [')
        f.write(",".join([json.dumps(STATE)] * 100_000))
        f.write("]}")
    probe = (
        "import resource, subprocess, sys\n"
        "n = 0\n"
        "with open(sys.argv[2]) as f:\n"
        "    p = subprocess.Popen([sys.argv[1], 'eval'], stdin=f, stdout=subprocess.PIPE)\n"
        "    while chunk := p.stdout.read(1 << 20):\n"
        "        n += chunk.count(b'mass_matrix')\n"
        "    p.wait()\n"
        "print(p.returncode, n, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
    )
    out = subprocess.run([sys.executable, "-c", probe, BIN, str(states)], capture_output=True, text=True, timeout=600)
    rc, n, rss_kib = map(int, out.stdout.split())
    assert rc == 0 and n == 100_000, out
    assert rss_kib < 100_000, f"peak RSS {rss_kib} KiB"


def test_an_output_on_a_mesh_of_the_urdf_is_refused(tmp_path):
    inertial = '<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>'
    mesh = tmp_path / "part.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    urdf = tmp_path / "r.urdf"
    urdf.write_text(
        f'<robot name="r"><link name="base">{inertial}<visual><geometry><mesh filename="part.obj"/></geometry>'
        f'</visual></link><link name="arm">{inertial}</link><joint name="j" type="revolute"><parent link="base"/>'
        '<child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    for args in [["render", "--urdf", str(urdf)], ["export-urdf", "--urdf", str(urdf)]]:
        p = run([*args, "-o", str(mesh)])
        assert p.returncode == 1 and "same file" in p.stderr and "mesh" in p.stderr, p.stderr
    assert mesh.read_text().startswith("v 0 0 0")
