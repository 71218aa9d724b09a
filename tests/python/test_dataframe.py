"""run_scenario(dataframe=True): the steps as a pandas DataFrame with the columns of
`cfsr run --series` (docs/cli.md#run-outputs), checked against that table read by pyarrow."""

import subprocess
import sys

import numpy as np
import pyarrow.parquet as pq

import cfsr

# A short controlled-floating approach (built-in robot and target, 4 s, logged at 10 Hz).
SCENARIO = "[simulation]\nduration = 4.0\n"


def test_dataframe_matches_the_series_table_of_cfsr_run(tmp_path):
    scenario = tmp_path / "short.toml"
    scenario.write_text(SCENARIO)
    table = tmp_path / "series.parquet"
    cli = [sys.executable, "-m", "cfsr", "run", str(scenario), "--quiet"]
    cli += ["--series", str(table), "--mcap", str(tmp_path / "run.mcap")]
    subprocess.run(cli, check=True, capture_output=True, timeout=300)
    expected = pq.read_table(table).to_pandas()

    out = cfsr.run_scenario(path=str(scenario), dataframe=True)
    df = out["series"]
    # One naming: the same columns, in the same order, and one row per step.
    assert list(df.columns) == list(expected.columns)
    assert list(df.columns[:3]) == ["t_s", "mode", "saturated"]
    assert len(df) == len(expected) > 20
    assert (df["mode"] == expected["mode"]).all() and set(df["mode"]) == {"controlled_floating"}
    assert (df["saturated"] == expected["saturated"]).all()
    numeric = [c for c in df.columns if c not in ("mode", "saturated")]
    np.testing.assert_allclose(df[numeric].to_numpy(), expected[numeric].to_numpy(), rtol=1e-12, atol=1e-12)

    # The columns mean what their names say: uniform time steps from 0 to the duration, a unit
    # base quaternion (xyzw), the end-effector to grasp distance from the two positions.
    t = df["t_s"].to_numpy()
    assert t[0] == 0.0 and abs(t[-1] - 4.0) < 1e-9 and np.ptp(np.diff(t)) < 1e-9
    q = df[[f"base_q_TB_{a}" for a in "xyzw"]].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-9)
    d = df[[f"grasp_r_T_{a}_m" for a in "xyz"]].to_numpy() - df[[f"ee_r_T_{a}_m" for a in "xyz"]].to_numpy()
    np.testing.assert_allclose(df["ee_to_grasp_m"], np.linalg.norm(d, axis=1), rtol=1e-12, atol=1e-12)
    assert abs(df["ee_to_grasp_m"].iloc[-1] - out["final_ee_error_m"]) < 1e-12

    # Without dataframe the series is the dict of arrays at every integration step: at the
    # logged times it holds the same values.
    plain = cfsr.run_scenario(path=str(scenario))["series"]
    assert isinstance(plain, dict) and len(plain["t"]) > len(t)
    at = np.searchsorted(plain["t"], t - 1e-9)
    np.testing.assert_allclose(plain["t"][at], t, rtol=0, atol=1e-9)
    np.testing.assert_allclose(plain["ee_error_m"][at], df["ee_to_grasp_m"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(plain["base_displacement_m"][at], df["base_displacement_m"], rtol=1e-12, atol=1e-12)
