"""Scenario runs from Python (issue 5): the default capture, the modes, Python controllers."""

import numpy as np
import pytest

import cfsr


def test_default_scenario_captures_and_reports_metrics():
    out = cfsr.run_scenario()
    assert out["mode"] == "controlled_floating" and out["stop"] == "duration"
    assert out["duration_s"] == pytest.approx(150.0)
    assert out["final_ee_error_m"] < 0.01
    for key in ("base_delta_v_mps", "max_base_force_n", "max_joint_torque_nm", "propellant_kg"):
        assert out[key] > 0.0
    series = out["series"]
    assert series["t"].shape == series["ee_error_m"].shape and series["t"][-1] == pytest.approx(150.0)
    assert series["ee_error_m"][-1] == pytest.approx(out["final_ee_error_m"])
    assert "[simulation]" in cfsr.default_scenario()


def test_modes_and_a_python_controller():
    floating = cfsr.run_scenario("capture", mode="free_floating")
    assert floating["base_delta_v_mps"] == 0.0 and floating["base_attitude_change_rad"] > 0.01
    calls = []

    def no_thrust(t, q, v, tau):
        calls.append(t)
        out = np.array(tau)
        out[:6] = 0.0  # switch the base thrusters off: the built-in arm law stays
        return out

    shaped = cfsr.run_scenario("capture", mode="free_flying", controller=no_thrust)
    assert shaped["base_delta_v_mps"] == 0.0 and len(calls) > 1000
    # Without thrust the held base drifts like a free-floating one.
    assert shaped["base_attitude_change_rad"] > 0.01


def test_scenario_errors():
    with pytest.raises(ValueError, match="simulation.dt"):
        cfsr.run_scenario("[simulation]\ndt = -1.0\n")
    with pytest.raises(ValueError, match="unknown key `colour`"):
        cfsr.run_scenario("colour = 3\n")
    with pytest.raises(ValueError, match="`mode` = \"hover\": unknown operation mode: expected one of"):
        cfsr.run_scenario(mode="hover")

    def broken(t, q, v, tau):
        raise RuntimeError("controller failed")

    with pytest.raises(RuntimeError, match="controller failed"):
        cfsr.run_scenario("capture", controller=broken)


def test_runs_over_the_limits_are_refused_before_they_start(tmp_path):
    """5e7 steps exceed the 1e7-step limit: refused at once, naming the keys and allow_large; a
    logged run whose estimated log exceeds 2 GB likewise (the same limits as `cfsr run`)."""
    import time

    long_run = "[simulation]\nduration = 1000000.0\ndt = 0.02\n"
    start = time.monotonic()
    with pytest.raises(ValueError, match=r"simulation\.duration.*simulation\.dt.*allow_large=True"):
        cfsr.run_scenario(long_run)
    big_log = "[simulation]\nduration = 100000.0\ndt = 0.02\nlog_every = 1\n"
    with pytest.raises(ValueError, match=r"log_every.*allow_large=True"):
        cfsr.run_scenario(big_log, mcap=str(tmp_path / "x.mcap"))
    assert time.monotonic() - start < 10
    assert not (tmp_path / "x.mcap").exists()
    # The steps of the same scenario without a log are under the limit: it is not refused for
    # its log size (a short duration keeps the test fast).
    out = cfsr.run_scenario("[simulation]\nduration = 1.0\ndt = 0.02\nlog_every = 1\n")
    assert out["duration_s"] == pytest.approx(1.0)
