"""Shared pieces of the campaign tests from Python: the Rust binary under test (CFSR_BIN), a
small campaign of short runs written to a fresh directory, and a two-process Dask cluster."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("CFSR_BIN", str(ROOT / "target" / "release" / "cfsr"))

#: Flight time of one run (s): long enough for every metric, short enough for a quick suite.
RUN_DURATION_S = 6.0


def campaign_text(runs, seed=11, scenario="short.toml"):
    """A campaign of `runs` runs of `scenario` with a normal, a uniform and a choice
    dispersion and a success condition (the format of docs/campaigns.md)."""
    return f"""
[campaign]
name = "python executors"
scenario = "{scenario}"
runs = {runs}
seed = {seed}

[campaign.success]
propellant_kg = {{ max = 0.00125 }}

[[dispersion]]
key = "target.angular_velocity"
distribution = "normal"
mean = [0.0, 0.0, 0.0035]
std = [0.0005, 0.0005, 0.001]

[[dispersion]]
key = "base.start_position"
distribution = "uniform"
low = [0.3, -9.5, 0.1]
high = [0.9, -8.5, 0.7]

[[dispersion]]
key = "gains.base_position_wn"
distribution = "choice"
values = [0.4, 0.5, 0.6]
"""


def write_campaign(directory, runs, duration_s=RUN_DURATION_S, seed=11):
    """Writes `short.toml` (the default scenario flown for `duration_s`) and `campaign.toml`
    into `directory`; returns the campaign file's path."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "short.toml").write_text(f"[simulation]\nduration = {duration_s}\n")
    path = directory / "campaign.toml"
    path.write_text(campaign_text(runs, seed))
    return path


def cli(args, **kwargs):
    """Runs the Rust binary with `args`; returns the CompletedProcess (text output)."""
    kwargs.setdefault("capture_output", True)
    kwargs.setdefault("text", True)
    kwargs.setdefault("timeout", 300)
    return subprocess.run([BIN, *args], **kwargs)


@pytest.fixture(scope="module")
def cluster():
    """A Dask cluster of two single-threaded worker processes on this machine."""
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0") as c:
        yield c


@pytest.fixture
def client(cluster):
    """A client of the module's two-worker cluster."""
    from dask.distributed import Client

    with Client(cluster) as c:
        yield c
