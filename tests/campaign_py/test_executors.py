"""cfsr.campaign: the Rust CLI, the Python local executor and a Dask LocalCluster give the
same rows (bit for bit, all columns but wall_s), a worker killed mid-campaign loses and
duplicates no run, `python -m cfsr campaign --scheduler` writes the CLI's files, and invalid
campaigns raise errors naming their key."""

import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import cfsr
import cfsr.campaign
from conftest import ROOT, campaign_text, cli, write_campaign

RUNS = 24


def assert_same_rows(a: pd.DataFrame, b: pd.DataFrame):
    """Same columns, dtypes and row order; every column but wall_s equal bit for bit."""
    assert list(a.columns) == list(b.columns)
    assert list(a.dtypes) == list(b.dtypes)
    assert len(a) == len(b)
    for name in a.columns:
        if name == "wall_s":
            continue
        x, y = a[name].to_numpy(), b[name].to_numpy()
        if x.dtype == np.float64:
            assert np.array_equal(x.view(np.uint64), y.view(np.uint64)), name
        else:
            assert list(x) == list(y), name


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The campaign file and the rows, summary and report of `cfsr campaign --out`."""
    directory = tmp_path_factory.mktemp("campaign")
    path = write_campaign(directory, RUNS)
    out = directory / "cli"
    done = cli(["campaign", str(path), "--out", str(out), "--workers", "2"])
    assert done.returncode == 0, done.stderr
    rows = pq.read_table(out / "runs.parquet").to_pandas()
    return path, rows, out


def test_cli_rows_are_one_per_run_with_dispersed_columns(reference):
    _, rows, _ = reference
    assert list(rows["run"]) == list(range(RUNS))
    assert set(rows["status"]) == {"ok"}
    assert "target.angular_velocity[2]" in rows.columns and "base.start_position[0]" in rows.columns
    # The uniform dispersion stays in its bounds; the choice takes only listed values.
    assert rows["base.start_position[1]"].between(-9.5, -8.5).all()
    assert set(rows["gains.base_position_wn"]) <= {0.4, 0.5, 0.6}
    # The success condition is exactly the threshold on the metric column.
    assert list(rows["success"]) == list(rows["propellant_kg"] <= 0.00125)


def test_python_local_executor_equals_cli(reference, tmp_path):
    path, expected, cli_out = reference
    for workers, chunk in [(1, None), (2, 5)]:
        rows = cfsr.campaign.run(path, workers=workers, chunk=chunk, out=tmp_path / f"w{workers}")
        assert_same_rows(rows, expected)
        assert_same_rows(pq.read_table(tmp_path / f"w{workers}" / "runs.parquet").to_pandas(), expected)
        assert pq.read_schema(tmp_path / f"w{workers}" / "runs.parquet") == pq.read_schema(cli_out / "runs.parquet")


def test_campaign_text_resolves_scenario_against_base_dir(reference):
    path, expected, _ = reference
    rows = cfsr.campaign.run(cfsr.campaign.Campaign(path.read_text(), base_dir=path.parent), chunk=7)
    assert_same_rows(rows, expected)


def test_dask_local_cluster_equals_cli(reference, client, tmp_path):
    path, expected, cli_out = reference
    rows = cfsr.campaign.run(path, client=client, out=tmp_path, chunk=3)
    assert_same_rows(rows, expected)
    written = pq.read_table(tmp_path / "runs.parquet").to_pandas()
    assert_same_rows(written, expected)
    # The summary is computed by the same Rust code from the same rows.
    assert json.loads((tmp_path / "summary.json").read_text()) == json.loads((cli_out / "summary.json").read_text())
    assert (tmp_path / "report.html").read_text().startswith("<!DOCTYPE html>")


def test_worker_killed_mid_campaign_loses_and_duplicates_no_run(tmp_path):
    from dask.distributed import Client, LocalCluster

    path = write_campaign(tmp_path, 30, duration_s=30.0)
    expected = cfsr.campaign.run(path, workers=2)
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0") as cluster:
        with Client(cluster) as client:
            before = client.run(os.getpid)
            killed = []

            def kill_a_busy_worker(done, runs):
                """After the first chunk, SIGKILLs a worker that is running a chunk."""
                if killed:
                    return
                busy = [w for w, keys in client.processing().items() if keys]
                assert busy, "no worker was running a chunk"
                killed.append(before[busy[0]])
                os.kill(before[busy[0]], signal.SIGKILL)

            rows = cfsr.campaign.run(path, client=client, chunk=2, progress=kill_a_busy_worker, out=tmp_path / "out")
            after = client.run(os.getpid)
    assert killed and killed[0] not in after.values(), "the worker was not replaced"
    assert_same_rows(rows, expected)
    written = pq.read_table(tmp_path / "out" / "runs.parquet").to_pandas()
    assert list(written["run"]) == list(range(30))
    assert_same_rows(written, expected)


def test_python_m_cfsr_campaign_on_a_scheduler(reference, cluster, tmp_path):
    path, expected, _ = reference
    out = tmp_path / "dask"
    done = subprocess.run(
        [sys.executable, "-m", "cfsr", "campaign", str(path), "--scheduler", cluster.scheduler_address, "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert f"{RUNS} runs on {cluster.scheduler_address}" in done.stdout
    assert_same_rows(pq.read_table(out / "runs.parquet").to_pandas(), expected)
    # Without --scheduler the command is the Rust program's (its usage error: status 2).
    usage = subprocess.run([sys.executable, "-m", "cfsr", "campaign", str(path), "--no-such-option"], capture_output=True)
    assert usage.returncode == 2


def test_materialized_run_reproduces_its_row(reference):
    path, expected, _ = reference
    plan = cfsr.campaign.Campaign(path)
    for index in (0, RUNS - 1):
        summary = cfsr.run_scenario(plan.materialize(index))
        for metric in ("final_ee_error_m", "propellant_kg", "max_base_force_n", "base_displacement_m"):
            assert summary[metric] == expected[metric][index], (index, metric)


@pytest.mark.parametrize(
    "edit, key",
    [
        (lambda t: t.replace("runs = 4", "rnus = 4"), "rnus"),
        (lambda t: t.replace('distribution = "uniform"', 'distribution = "uniformly"'), "distribution"),
        (lambda t: t.replace('key = "gains.base_position_wn"', 'key = "gains.no_such_gain"'), "gains.no_such_gain"),
        (lambda t: t.replace("runs = 4", "runs = -4"), "runs"),
    ],
)
def test_invalid_campaign_raises_naming_the_key(tmp_path, edit, key):
    write_campaign(tmp_path, 4)
    text = edit(campaign_text(4))
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        cfsr.campaign.run(cfsr.campaign.Campaign(text, base_dir=tmp_path))
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    done = subprocess.run(
        [sys.executable, "-m", "cfsr", "campaign", str(bad), "--scheduler", "tcp://127.0.0.1:1"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 1 and key in done.stderr, done.stderr


def test_chunk_outside_the_runs_is_refused(tmp_path):
    path = write_campaign(tmp_path, 4)
    plan = cfsr.campaign.Campaign(path)
    with pytest.raises(ValueError, match=r"\[3, 5\)"):
        cfsr.campaign.run_chunk(plan.text, plan.base_dir, 3, 5)
    with pytest.raises(ValueError, match="chunk"):
        cfsr.campaign.run(plan, chunk=0)


def test_example_campaign_on_dask_equals_the_cli_rows(client, tmp_path):
    """The 1000-run example (examples/campaigns/capture_dispersions.toml) through the Dask
    cluster gives the rows of `cfsr campaign` bit for bit (all but wall_s). The CLI's rows come
    from CFSR_EXAMPLE_OUT (the test command's example run) or are computed here."""
    example = ROOT / "examples" / "campaigns" / "capture_dispersions.toml"
    out = os.environ.get("CFSR_EXAMPLE_OUT")
    if out is None:
        out = tmp_path / "cli"
        done = cli(["campaign", str(example), "--out", str(out), "--quiet"], timeout=900)
        assert done.returncode == 0, done.stderr
    rows = pq.read_table(Path(out) / "runs.parquet").to_pandas()
    assert len(rows) == 1000
    on_dask = cfsr.campaign.run(example, client=client, out=tmp_path / "dask")
    assert_same_rows(rows, on_dask)
    assert_same_rows(rows, pq.read_table(tmp_path / "dask" / "runs.parquet").to_pandas())


def assert_same_tables_bit_for_bit(a: pa.Table, b: pa.Table, skip=("wall_s",)):
    """Same schema (footers aside) and, in every column but `skip`, the same values: floats by
    their 64 bits (a NaN equals only the same NaN), nulls at the same rows."""
    assert a.schema.remove_metadata() == b.schema.remove_metadata()
    assert a.num_rows == b.num_rows
    for field in a.schema:
        if field.name in skip:
            continue
        x, y = a.column(field.name), b.column(field.name)
        assert x.is_null().to_pylist() == y.is_null().to_pylist(), field.name
        if pa.types.is_floating(field.type):
            bits = [c.fill_null(0.0).to_numpy(zero_copy_only=False).view(np.uint64) for c in (x, y)]
            differ = np.flatnonzero(bits[0] != bits[1])
            assert differ.size == 0, f"{field.name}: {differ.size} rows differ, first {differ[:5].tolist()}"
        else:
            assert x.to_pylist() == y.to_pylist(), field.name


def rows_sha256(table: pa.Table, skip=()) -> str:
    """The row checksum of a table's footer (`cfsr.rows.sha256`, src/campaign/identity.rs),
    recomputed: per value a type tag and its little-endian bytes (floats by their bits, text
    with its length), 0xff after each row; `skip` leaves columns out."""
    tags = {"double": 0, "int64": 1, "uint64": 2, "bool": 3, "string": 4}
    columns = []
    for field in table.schema:
        if field.name in skip:
            continue
        column = table.column(field.name)
        assert column.null_count == 0, field.name
        tag = tags[str(field.type)]
        if tag == 4:
            columns.append([b"\x04" + len(s).to_bytes(8, "little") + s for s in (v.encode() for v in column.to_pylist())])
        elif tag == 3:
            columns.append([bytes([3, int(v)]) for v in column.to_pylist()])
        else:
            raw = column.to_numpy(zero_copy_only=False).astype({0: "<f8", 1: "<i8", 2: "<u8"}[tag])
            columns.append([bytes([tag]) + raw[i : i + 1].tobytes() for i in range(len(raw))])
    digest = hashlib.sha256()
    for row in zip(*columns):
        digest.update(b"".join(row) + b"\xff")
    return f"{table.num_rows}:{digest.hexdigest()}"


def test_free_capture_campaign_on_dask_equals_the_cli_bit_for_bit(client, tmp_path):
    """Issue 30: the 1000-run campaign of a FREE target (grasp, rigidification, detumble:
    examples/campaigns/capture_free_dispersions.toml) on the two-process Dask cluster gives
    the rows of `cfsr campaign` bit for bit: every column but wall_s (the only one that
    measures the execution), floats by their bits. Both tables carry the same campaign
    identity, each footer's row checksum is that of its own rows, and without wall_s the two
    checksums are equal. The CLI's rows come from CFSR_FREE_CAPTURE_OUT (the test command's
    run of the example) or are computed here."""
    example = ROOT / "examples" / "campaigns" / "capture_free_dispersions.toml"
    out = os.environ.get("CFSR_FREE_CAPTURE_OUT")
    if out is None:
        out = tmp_path / "cli"
        done = cli(["campaign", str(example), "--out", str(out), "--quiet"], timeout=900)
        assert done.returncode == 0, done.stderr
    cli_dir, dask_dir = Path(out), tmp_path / "dask"
    expected = pq.read_table(cli_dir / "runs.parquet")
    assert expected.column("run").to_pylist() == list(range(1000))

    on_dask = cfsr.campaign.run(example, client=client, out=dask_dir)
    written = pq.read_table(dask_dir / "runs.parquet")
    assert_same_tables_bit_for_bit(expected, written)
    assert_same_rows(expected.to_pandas(), on_dask)
    for table in (expected, written):  # wall_s: measured, so only plausible
        wall = table.column("wall_s").to_numpy()
        assert np.isfinite(wall).all() and (wall > 0).all()

    # The runs are free-target captures judged on the capture metrics, not a vacuous table.
    rows = expected.to_pandas()
    assert set(rows["status"]) == {"ok"}
    assert (rows["captured"] == 1.0).mean() > 0.9
    assert 0 < rows["success"].sum() <= 1000
    conditions = (
        (rows["captured"] == 1.0)
        & (rows["final_stack_rate_deg_s"] <= 0.015)
        & (rows["peak_grasp_force_n"] <= 15.0)
        & (rows["propellant_kg"] <= 0.05)
    )
    assert list(rows["success"]) == list(conditions)

    # Identity and checksums (docs/campaigns.md#identity-lock-and-checksums).
    footers = [pq.read_metadata(d / "runs.parquet").metadata for d in (cli_dir, dask_dir)]
    summaries = [json.loads((d / "summary.json").read_text()) for d in (cli_dir, dask_dir)]
    identities = {f[b"cfsr.campaign.identity"].decode() for f in footers} | {s["identity"] for s in summaries}
    assert len(identities) == 1 and len(identities.pop()) == 64
    for footer, table in zip(footers, (expected, written)):
        assert footer[b"cfsr.rows.sha256"].decode() == rows_sha256(table)
    assert rows_sha256(expected, skip=("wall_s",)) == rows_sha256(written, skip=("wall_s",))
    # The summary is computed by the same Rust code from the same rows.
    assert summaries[0] == summaries[1]


def test_python_parts_are_the_cli_format_and_resume_flies_only_the_rest(reference, tmp_path):
    """A Python campaign stopped after its first chunk leaves a part that `cfsr campaign
    --resume` reads (one format, one writer): the CLI flies only the other runs, and the
    table equals the uninterrupted one."""
    path, expected, _ = reference
    out = tmp_path / "stopped"

    def stop_after_first_chunk(done, runs):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cfsr.campaign.run(path, workers=1, chunk=4, out=out, progress=stop_after_first_chunk)
    parts = sorted((out / ".runs.parts").glob("part-*.parquet"))
    assert len(parts) == 1
    footer = pq.read_metadata(parts[0]).metadata
    assert footer[b"cfsr.campaign.identity"].decode() == json.loads((reference[2] / "summary.json").read_text())["identity"]
    done = cli(["campaign", str(path), "--out", str(out), "--resume", "--workers", "2"])
    assert done.returncode == 0, done.stderr
    assert f"/ {RUNS - 4} runs" in done.stderr and "(4 already written)" in done.stderr, done.stderr
    assert_same_rows(pq.read_table(out / "runs.parquet").to_pandas(), expected)
    assert not (out / ".runs.parts").exists()
    # Python resumes a directory the same way, flying nothing when every run is written.
    flown = []
    rows = cfsr.campaign.run(path, workers=2, out=out, resume=True, progress=lambda d, n: flown.append(d))
    assert flown == [] and len(rows) == RUNS
    assert_same_rows(rows, expected)


def test_python_refuses_a_locked_directory_and_another_campaigns_resume(reference, tmp_path):
    path, _, _ = reference
    out = tmp_path / "locked"
    plan = cfsr.campaign.Campaign(path)
    holder = cfsr._cfsr.CampaignOutput(plan.text, plan.base_dir, str(out))
    with pytest.raises(ValueError, match=f"being written by another campaign \\(pid {os.getpid()}\\)"):
        cfsr.campaign.run(path, workers=1, out=out)
    done = cli(["campaign", str(path), "--out", str(out)])
    assert done.returncode == 1 and f"pid {os.getpid()}" in done.stderr, done.stderr
    holder.finish()
    other = write_campaign(tmp_path / "other", 4, seed=12)
    with pytest.raises(ValueError, match="belongs to campaign identity"):
        cfsr.campaign.run(other, workers=1, out=out, resume=True)


def test_python_arguments_are_checked_before_anything_runs(reference, tmp_path):
    path, _, _ = reference
    slow = write_campaign(tmp_path / "slow", 4, duration_s=600.0)
    for kwargs, error, text in [
        ({"progress": 5}, TypeError, "progress"),
        ({"client": 42, "workers": None}, TypeError, "client"),
        ({"chunk": 0}, ValueError, "chunk"),
        ({"resume": True}, ValueError, "resume"),
    ]:
        start = time.monotonic()
        with pytest.raises(error, match=text):
            cfsr.campaign.run(slow, **{"workers": 1, **kwargs})
        assert time.monotonic() - start < 5.0, kwargs
    with pytest.raises(TypeError, match="dict"):
        cfsr.campaign.run({"campaign": {"runs": 2}})
    start = time.monotonic()
    done = subprocess.run(
        [sys.executable, "-m", "cfsr", "campaign", str(path), "--scheduler", "tcp://127.0.0.1:1", "--chunk", "0"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2 and "--chunk" in done.stderr, done.stderr
    assert time.monotonic() - start < 10.0


def test_a_scheduler_address_is_accepted_as_the_client(reference, cluster):
    path, expected, _ = reference
    assert_same_rows(cfsr.campaign.run(path, client=cluster.scheduler_address, chunk=6), expected)
