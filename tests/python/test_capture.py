"""The capture of a free target from Python (docs/capture.md): the servicer's q and v series of
``run_scenario`` together with the target series conserve the total momentum of servicer and
target through the compliant grasp and the rigidification, in a free-floating capture in free
space. The servicer's momentum comes from Pinocchio on the URDF that ``cfsr export-urdf``
writes, the target's from its mass and inertia."""

import subprocess
import sys
import tomllib

import numpy as np
import pinocchio as pin
import pytest

import cfsr


def quat_matrix(q):
    """Rotation matrix of a Hamilton quaternion (x, y, z, w)."""
    x, y, z, w = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def cli(*args):
    """Runs ``python -m cfsr ARGS`` (the cfsr command line) and returns its standard output."""
    return subprocess.run([sys.executable, "-m", "cfsr", *args], check=True, capture_output=True, text=True).stdout


@pytest.fixture(scope="module")
def capture(tmp_path_factory):
    """A free-floating capture-detumble in free space (no orbit, no environment), 50 s."""
    text = cli("scenario", "capture-detumble")
    text = text.replace("enabled = true", "enabled = false", 1).replace("duration = 90.0", "duration = 50.0", 1)
    scenario = tomllib.loads(text)
    assert scenario["environment"]["enabled"] is False and scenario["simulation"]["duration"] == 50.0
    out = cfsr.run_scenario(text, mode="free_floating")
    urdf = tmp_path_factory.mktemp("urdf") / "servicer.urdf"
    cli("export-urdf", "-o", str(urdf))
    return out, scenario, str(urdf)


def logged_steps(s):
    """Index into the per-step series of each logged step."""
    k = np.searchsorted(s["t"], s["t_logged"] - 1e-9)
    assert np.abs(s["t"][k] - s["t_logged"]).max() < 1e-12
    return k


def momenta(out, scenario, urdf):
    """Total linear momentum (kg m/s) and angular momentum about the origin (kg m²/s) of
    servicer + target at every logged step, and the servicer's linear momentum alone."""
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    data = model.createData()
    s = out["series"]
    tgt = scenario["target"]
    m_t = tgt["mass"]
    inertia_c = np.diag(tgt["inertia"])
    p_tot, l_tot, p_srv = [], [], []
    for j, k in enumerate(logged_steps(s)):
        q, v = s["q"][j], s["v"][j]
        hg = pin.computeCentroidalMomentum(model, data, q, v)
        c = data.com[0]
        p_s, l_s = hg.linear.copy(), hg.angular + np.cross(c, hg.linear)
        r, v_t, w_t = s["target_position"][k], s["target_velocity"][k], s["target_angular_velocity"][k]
        rot = quat_matrix(s["target_quaternion"][k])
        p_t = m_t * v_t
        l_t = rot @ inertia_c @ rot.T @ w_t + np.cross(r, p_t)
        p_tot.append(p_s + p_t)
        l_tot.append(l_s + l_t)
        p_srv.append(p_s)
    return np.array(p_tot), np.array(l_tot), np.array(p_srv)


def test_series_hold_the_servicer_state_every_step(capture):
    out, scenario, _ = capture
    s = out["series"]
    robot = cfsr.Robot.default()
    every = scenario["simulation"]["log_every"]
    n = (len(s["t"]) - 1) // every + 1 + ((len(s["t"]) - 1) % every != 0)
    assert s["q"].shape == (n, robot.nq) and s["v"].shape == (n, robot.nv)
    assert s["t_logged"][0] == 0.0 and s["t_logged"][-1] == pytest.approx(50.0)
    assert np.diff(s["t_logged"]) == pytest.approx(every * scenario["simulation"]["dt"])
    assert out["captured"] is True
    # The joints move while reaching; the quaternion stays unit.
    assert np.ptp(s["q"][:, 7:], axis=0).max() > 0.1
    assert np.abs(np.linalg.norm(s["q"][:, 3:7], axis=1) - 1).max() < 1e-12


def test_total_momentum_is_conserved_through_the_capture(capture):
    out, scenario, urdf = capture
    p, l, p_srv = momenta(out, scenario, urdf)
    t = out["series"]["t_logged"]
    rigid_s = out["capture_time_s"] + scenario["capture"]["rigid_after"]
    assert t[-1] > rigid_s + 1.0, "the run goes on after the rigidification"
    # The servicer's own momentum changes (arm reaching, then the grasp impulse) ...
    scale = np.abs(p_srv).max()
    assert scale > 1.0
    # ... the total linear momentum (zero at the start: both at rest but the target's tumble)
    # stays zero, and the angular momentum (the target's tumble) stays constant.
    # Through the approach, the contact and the compliant phase (RK4 substeps of the coupled
    # bodies) to 1e-9 of the servicer's peak; with the rigid stack after it to 5e-8 (the first
    # steps after the rigidification add about 1.5e-8).
    compliant = t <= rigid_s + 1e-9
    assert np.abs(p[compliant]).max() < 1e-9 * scale
    assert np.abs(p).max() < 5e-8 * scale
    l0 = l[0]
    assert np.linalg.norm(l0) > 1.0
    assert np.abs(l[compliant] - l0).max() < 1e-9 * np.linalg.norm(l0)
    assert np.abs(l - l0).max() < 1e-8 * np.linalg.norm(l0)
