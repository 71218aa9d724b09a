"""Tests of the orbit, environment and simulator bindings of the ``cfsr`` Python package.

Physics checks against closed forms (Clohessy-Wiltshire relative motion, conservation laws in
free space) plus the binding contract: control inputs (None, held array, callable),
exception propagation from callables, ValueErrors for bad arguments, ``run`` output shapes
and stop reasons.

Run from the repository root after ``.venv/bin/pip install ./crates/cfsr-py``:
    .venv/bin/python -m pytest -q tests/python
"""

import math

import numpy as np
import pytest

import cfsr



def one_body_urdf(mass, ixx, iyy, izz):
    """One rigid body, CoM at its origin, diagonal (principal) inertia: a free-floating base."""
    return f"""<?xml version="1.0"?>
<robot name="block">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{mass}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/>
    </inertial>
  </link>
</robot>
"""


IDENTITY_QUAT = [0.0, 0.0, 0.0, 1.0]


@pytest.fixture(scope="module")
def block():
    return cfsr.Robot.from_urdf_string(one_body_urdf(120.0, 20.0, 30.0, 40.0))


@pytest.fixture(scope="module")
def servicer():
    return cfsr.Robot.default()


def random_state(robot, seed, speed=0.1):
    rng = np.random.default_rng(seed)
    q = robot.random_configuration(seed)
    v = speed * rng.standard_normal(robot.nv)
    return q, v


# ---------------------------------------------------------------------------------------------
# Orbit and Environment


def test_circular_orbit_elements_and_state():
    orbit = cfsr.Orbit.circular(altitude=500e3)
    radius = cfsr.EARTH_RADIUS + 500e3
    n = math.sqrt(cfsr.EARTH_MU / radius**3)
    assert orbit.mean_motion == pytest.approx(n, rel=1e-14)
    assert orbit.period == pytest.approx(2 * math.pi / n, rel=1e-14)
    assert orbit.mu == cfsr.EARTH_MU
    assert orbit.elements["a"] == pytest.approx(radius, rel=1e-15)
    assert orbit.elements["e"] == 0.0

    same = cfsr.Orbit.circular(radius=radius)
    assert same.mean_motion == orbit.mean_motion

    s = orbit.state(0.0)
    assert set(s) == {"position_eci", "velocity_eci", "acceleration_eci", "lvlh_to_eci", "omega", "omega_dot", "radius"}
    assert s["position_eci"].shape == (3,) and s["lvlh_to_eci"].shape == (3, 3)
    np.testing.assert_allclose(s["position_eci"], [radius, 0.0, 0.0], rtol=1e-14)
    np.testing.assert_allclose(s["velocity_eci"], [0.0, n * radius, 0.0], rtol=1e-14, atol=1e-9)
    np.testing.assert_allclose(s["omega"], [0.0, 0.0, n], rtol=1e-12)
    np.testing.assert_allclose(s["omega_dot"], 0.0, atol=1e-18)
    assert s["radius"] == pytest.approx(radius, rel=1e-15)

    # A quarter period later the target is on the y axis; the LVLH frame has turned with it.
    s = orbit.state(orbit.period / 4)
    np.testing.assert_allclose(s["position_eci"], [0.0, radius, 0.0], atol=1e-6)
    c = s["lvlh_to_eci"]
    np.testing.assert_allclose(c.T @ c, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(c[:, 0], s["position_eci"] / s["radius"], atol=1e-14)
    np.testing.assert_allclose(c[:, 2], [0.0, 0.0, 1.0], atol=1e-14)


def test_keplerian_orbit():
    a, e = 7.0e6, 0.1
    orbit = cfsr.Orbit.keplerian(a=a, e=e, i=0.5, raan=0.3, argp=1.0, nu=0.2)
    assert orbit.mean_motion == pytest.approx(math.sqrt(cfsr.EARTH_MU / a**3), rel=1e-14)
    s0 = orbit.state(0.0)
    p = a * (1 - e * e)
    assert s0["radius"] == pytest.approx(p / (1 + e * math.cos(0.2)), rel=1e-12)
    # Periodic.
    s1 = orbit.state(orbit.period)
    np.testing.assert_allclose(s1["position_eci"], s0["position_eci"], rtol=0, atol=1e-5)
    # Angular momentum along the orbit normal (z LVLH) and |h| = r^2 omega_z.
    h = np.cross(s0["position_eci"], s0["velocity_eci"])
    np.testing.assert_allclose(s0["lvlh_to_eci"][:, 2], h / np.linalg.norm(h), atol=1e-14)
    assert s0["omega"][2] == pytest.approx(np.linalg.norm(h) / s0["radius"] ** 2, rel=1e-12)
    assert s0["omega_dot"][2] != 0.0  # eccentric: the frame rate changes

    moon = cfsr.Orbit.keplerian(a=2.0e6, mu=4.9048695e12)
    assert moon.mu == 4.9048695e12
    assert moon.mean_motion == pytest.approx(math.sqrt(4.9048695e12 / 2.0e6**3), rel=1e-14)


def test_orbit_and_environment_errors():
    with pytest.raises(ValueError):
        cfsr.Orbit.circular()
    with pytest.raises(ValueError):
        cfsr.Orbit.circular(altitude=500e3, radius=7e6)
    with pytest.raises(ValueError):
        cfsr.Orbit.circular(altitude=float("nan"))
    with pytest.raises(ValueError):
        cfsr.Orbit.circular(radius=-1.0)
    with pytest.raises(ValueError):
        cfsr.Orbit.keplerian(a=7e6, e=1.0)
    with pytest.raises(ValueError):
        cfsr.Orbit.keplerian(a=7e6, i=float("inf"))
    with pytest.raises(ValueError):
        cfsr.Orbit.keplerian(a=7e6, mu=0.0)
    orbit = cfsr.Orbit.circular(altitude=500e3)
    with pytest.raises(ValueError):
        orbit.state(float("nan"))
    with pytest.raises(ValueError, match="relative_gravity"):
        cfsr.Environment(orbit, relative_gravity="quadratic")


def test_environment_attributes():
    orbit = cfsr.Orbit.circular(altitude=500e3)
    env = cfsr.Environment(orbit=orbit)
    assert env.relative_gravity == "nonlinear" and env.gravity_gradient is True
    env = cfsr.Environment(orbit=orbit, relative_gravity="linear", gravity_gradient=False)
    assert env.relative_gravity == "linear" and env.gravity_gradient is False
    assert env.orbit.mean_motion == orbit.mean_motion
    with pytest.warns(DeprecationWarning, match="relative_gravity=None"):
        assert cfsr.Environment(orbit, relative_gravity=None).relative_gravity == "off"
    assert cfsr.Environment(orbit, relative_gravity="off").relative_gravity == "off"
    assert "Environment(" in repr(env) and "Orbit(" in repr(orbit)


# ---------------------------------------------------------------------------------------------
# (a) Clohessy-Wiltshire


def clohessy_wiltshire(n, t, r0, v0):
    x0, y0, z0 = r0
    u0, v0_, w0 = v0
    s, c = math.sin(n * t), math.cos(n * t)
    x = (4 - 3 * c) * x0 + s / n * u0 + 2 / n * (1 - c) * v0_
    y = 6 * (s - n * t) * x0 + y0 - 2 / n * (1 - c) * u0 + (4 * s - 3 * n * t) / n * v0_
    z = c * z0 + s / n * w0
    return np.array([x, y, z])


def test_clohessy_wiltshire_linear_gravity(block):
    orbit = cfsr.Orbit.circular(altitude=500e3)
    env = cfsr.Environment(orbit=orbit, relative_gravity="linear", gravity_gradient=False)
    sim = cfsr.Simulator(block, environment=env, dt=0.1)
    r0 = [10.0, -20.0, 5.0]
    v0 = [0.01, -0.02, 0.005]  # body axes = Hill axes (identity attitude)
    sim.reset(r0 + IDENTITY_QUAT, v0 + [0.0, 0.0, 0.0], t=0.0)
    out = sim.run(600.0)
    assert out["stop"] == "duration"
    assert sim.t == pytest.approx(600.0, abs=1e-9)
    expected = clohessy_wiltshire(orbit.mean_motion, 600.0, r0, v0)
    assert np.max(np.abs(sim.q[:3] - expected)) < 1e-7
    assert np.max(np.abs(out["q"][-1, :3] - expected)) < 1e-7
    # The samples along the way follow the closed form too.
    for k in (0, 1000, 3000):
        np.testing.assert_allclose(
            out["q"][k, :3], clohessy_wiltshire(orbit.mean_motion, out["t"][k], r0, v0), rtol=0, atol=1e-7
        )


# ---------------------------------------------------------------------------------------------
# (b) conservation in free space


def test_free_floating_conservation(servicer):
    sim = cfsr.Simulator(servicer, dt=0.005)
    assert sim.environment is None
    q0, v0 = random_state(servicer, 3)
    sim.reset(q0, v0)
    out = sim.run(5.0)
    assert out["stop"] == "duration"
    assert out["t"].shape == (1001,)
    h, e = out["momentum"], out["kinetic_energy"]
    np.testing.assert_allclose(h[0], servicer.momentum(q0, v0), rtol=1e-14, atol=1e-14)
    assert e[0] == pytest.approx(servicer.kinetic_energy(q0, v0), rel=1e-14)
    scale = np.max(np.abs(h[0]))
    np.testing.assert_allclose(h, np.broadcast_to(h[0], h.shape), rtol=1e-9, atol=1e-9 * scale)
    np.testing.assert_allclose(e, e[0], rtol=1e-9)
    # The system CoM moves at constant velocity p / m.
    com_rate = (out["com"][-1] - out["com"][0]) / 5.0
    np.testing.assert_allclose(com_rate, h[0, :3] / servicer.total_mass, rtol=1e-8, atol=1e-12)
    # And something actually moved.
    assert np.max(np.abs(out["q"][-1] - q0)) > 1e-2


# ---------------------------------------------------------------------------------------------
# (c) callable control vs held array


def test_callable_constant_equals_array(servicer):
    orbit = cfsr.Orbit.circular(altitude=500e3)
    env = cfsr.Environment(orbit, relative_gravity="nonlinear", gravity_gradient=True)
    q0, v0 = random_state(servicer, 5)
    q0[:3] = [3.0, -2.0, 1.0]
    tau = np.random.default_rng(7).standard_normal(servicer.nv)
    calls = []

    def constant(t, q, v):
        calls.append(t)
        assert q.shape == (servicer.nq,) and v.shape == (servicer.nv,)
        return tau

    a = cfsr.Simulator(servicer, environment=env, dt=0.01)
    b = cfsr.Simulator(servicer, environment=env, dt=0.01)
    for sim in (a, b):
        sim.reset(q0, v0, t=100.0)
    a.step(tau)
    b.step(constant)
    # Four RK4 stages: t, t + dt/2 (twice), t + dt.
    np.testing.assert_allclose(calls, [100.0, 100.005, 100.005, 100.01], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.v, b.v)
    ra = a.run(0.5, control=tau, record_every=5)
    rb = b.run(0.5, control=constant, record_every=5)
    for key in ("t", "q", "v", "com", "momentum", "kinetic_energy"):
        np.testing.assert_array_equal(ra[key], rb[key], err_msg=key)
    np.testing.assert_array_equal(a.q, b.q)
    assert a.t == b.t

    # Lists work as tau too; None and zeros are the same input.
    c = cfsr.Simulator(servicer, environment=env, dt=0.01)
    d = cfsr.Simulator(servicer, environment=env, dt=0.01)
    c.reset(q0, v0)
    d.reset(q0, v0)
    c.step(None)
    d.step([0.0] * servicer.nv)
    np.testing.assert_array_equal(c.v, d.v)


def test_callable_sees_the_state(block):
    """A state-feedback law (velocity damping) evaluated by the simulator at its stages."""
    sim = cfsr.Simulator(block, dt=0.01)
    sim.reset([0, 0, 0] + IDENTITY_QUAT, [1.0, 0, 0, 0, 0, 0.2])
    out = sim.run(2.0, control=lambda t, q, v: -50.0 * v)
    # Linear: m dv/dt = -50 v (base axes rotate, but |v_lin| decays at rate 50 / m).
    speed = np.linalg.norm(out["v"][:, :3], axis=1)
    np.testing.assert_allclose(speed, np.exp(-50.0 / 120.0 * out["t"]), rtol=1e-8)


# ---------------------------------------------------------------------------------------------
# (d) exceptions from callables


class Boom(Exception):
    pass


def test_exception_propagates_from_step(servicer):
    sim = cfsr.Simulator(servicer, dt=0.01)
    q0, v0 = random_state(servicer, 9)
    sim.reset(q0, v0, t=1.0)

    def bad(t, q, v):
        raise Boom("from the control law")

    with pytest.raises(Boom, match="from the control law"):
        sim.step(bad)
    # The failed step changed nothing.
    np.testing.assert_array_equal(sim.q, q0)
    np.testing.assert_array_equal(sim.v, v0)
    assert sim.t == 1.0
    # The simulator still works afterwards.
    sim.step(np.zeros(servicer.nv))
    assert sim.t == pytest.approx(1.01)


def test_exception_propagates_from_run(servicer):
    sim = cfsr.Simulator(servicer, dt=0.01)
    q0, v0 = random_state(servicer, 10)
    sim.reset(q0, v0)
    zero = np.zeros(servicer.nv)

    def late(t, q, v):
        if t > 0.0499:
            raise KeyError("late failure")
        return zero

    with pytest.raises(KeyError, match="late failure"):
        sim.run(1.0, control=late)
    # Stopped inside the step starting at t = 0.04 (at its last stage, t + dt); the state is
    # that of the last completed step.
    assert sim.t == pytest.approx(0.04)

    def wrong_length(t, q, v):
        return np.zeros(servicer.nv + 1)

    with pytest.raises(ValueError, match="tau"):
        sim.step(wrong_length)
    with pytest.raises(TypeError, match="tau"):
        sim.run(1.0, control=lambda t, q, v: "not an array")
    with pytest.raises(ValueError):
        sim.step(lambda t, q, v: np.full(servicer.nv, np.nan))
    with pytest.raises(TypeError):
        sim.step(lambda t: zero)  # wrong signature: Python's own TypeError
    assert sim.t == pytest.approx(0.04)


def test_adaptive_integrator_long_coast(block):
    # rk45: a 6000 s coast in 60 s outputs, each integrated by adaptive DP5(4) sub-steps.
    orbit = cfsr.Orbit.circular(altitude=500e3)
    env = cfsr.Environment(orbit=orbit, relative_gravity="linear", gravity_gradient=False)
    sim = cfsr.Simulator(block, environment=env, dt=60.0, integrator="rk45", rtol=1e-12, atol=1e-12)
    r0 = [10.0, -20.0, 5.0]
    v0 = [0.01, -0.02, 0.005]
    sim.reset(r0 + IDENTITY_QUAT, v0 + [0.0, 0.0, 0.0])
    out = sim.run(6000.0)
    assert out["q"].shape[0] == 101
    expected = clohessy_wiltshire(orbit.mean_motion, 6000.0, r0, v0)
    assert np.max(np.abs(sim.q[:3] - expected)) < 1e-6


# ---------------------------------------------------------------------------------------------
# (e) argument errors


def test_integrator_names(block):
    assert cfsr.Simulator(block, integrator="rk4").integrator == "rk4"
    assert cfsr.Simulator(block, integrator="rk45").integrator == "rk45"
    with pytest.raises(ValueError, match="rk4"):
        cfsr.Simulator(block, integrator="euler")
    with pytest.raises(ValueError, match="rtol"):
        cfsr.Simulator(block, integrator="rk45", rtol=-1.0)


def test_bad_arguments(block, servicer):
    for dt in (0.0, -0.1, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="dt"):
            cfsr.Simulator(block, dt=dt)
    with pytest.raises(TypeError):
        cfsr.Simulator(block, environment="leo")

    sim = cfsr.Simulator(servicer, dt=0.01)
    nq, nv = servicer.nq, servicer.nv
    assert (sim.nq, sim.nv) == (nq, nv)
    q0 = servicer.neutral()
    for tau in (np.zeros(nv + 1), np.zeros(nv - 1), np.zeros((1, nv)), [1.0, 2.0]):
        with pytest.raises(ValueError, match="tau"):
            sim.step(tau)
        with pytest.raises(ValueError, match="tau"):
            sim.run(0.1, control=tau)
    tau = np.zeros(nv)
    tau[2] = np.nan
    with pytest.raises(ValueError, match="tau"):
        sim.step(tau)

    # NaN / wrong-length / non-unit-quaternion states; nothing changes on failure.
    sim.reset(q0, np.zeros(nv), t=2.0)
    bad_q = q0.copy()
    bad_q[0] = np.nan
    with pytest.raises(ValueError, match="q"):
        sim.reset(bad_q, np.zeros(nv))
    bad_v = np.zeros(nv)
    bad_v[4] = np.inf
    with pytest.raises(ValueError, match="v"):
        sim.reset(q0, bad_v)
    with pytest.raises(ValueError):
        sim.reset(q0, np.zeros(nv), t=float("nan"))
    with pytest.raises(ValueError, match="q"):
        sim.reset(q0[:-1], np.zeros(nv))
    with pytest.raises(ValueError, match="v"):
        sim.reset(q0, np.zeros(nv + 2))
    unnormalized = q0.copy()
    unnormalized[3:7] = [0.0, 0.0, 0.0, 2.0]
    with pytest.raises(ValueError, match="quaternion"):
        sim.reset(unnormalized, np.zeros(nv))
    assert sim.t == 2.0
    np.testing.assert_array_equal(sim.q, q0)

    # v defaults to rest.
    sim.reset(q0, v=None, t=0.5)
    np.testing.assert_array_equal(sim.v, np.zeros(nv))
    assert sim.t == 0.5

    for duration in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="duration"):
            sim.run(duration)
    with pytest.raises(ValueError, match="record_every"):
        sim.run(1.0, record_every=0)
    for d in (-1.0, float("nan")):
        with pytest.raises(ValueError, match="stop_distance"):
            sim.stop_distance = d


def test_state_accessors_are_copies(block):
    sim = cfsr.Simulator(block, dt=0.1)
    q = sim.q
    np.testing.assert_array_equal(q, block.neutral())
    q[0] = 5.0
    assert sim.q[0] == 0.0
    assert sim.t == 0.0 and sim.dt == 0.1
    assert "Simulator(" in repr(sim)


# ---------------------------------------------------------------------------------------------
# (f) run output and stop reasons


def test_run_shapes_and_record_every(servicer):
    sim = cfsr.Simulator(servicer, dt=0.1)
    nq, nv = servicer.nq, servicer.nv
    out = sim.run(1.0, record_every=3)  # 10 steps: samples at 0, 3, 6, 9 and the last (10)
    assert out["stop"] == "duration"
    n = 5
    shapes = {k: np.shape(v) for k, v in out.items() if k != "stop"}
    assert shapes == {
        "t": (n,),
        "q": (n, nq),
        "v": (n, nv),
        "com": (n, 3),
        "momentum": (n, 6),
        "kinetic_energy": (n,),
        "tau": (n, nv),
    }
    np.testing.assert_allclose(out["t"], [0.0, 0.3, 0.6, 0.9, 1.0], atol=1e-12)
    assert all(out[k].dtype == np.float64 for k in shapes)

    out = sim.run(0.5)
    assert out["t"].shape == (6,)
    np.testing.assert_allclose(out["t"], 1.0 + 0.1 * np.arange(6), atol=1e-12)

    out = sim.run(0.0)
    assert out["t"].shape == (1,) and out["q"].shape == (1, nq) and out["stop"] == "duration"


def test_stop_target_distance(block):
    sim = cfsr.Simulator(block, dt=0.01)
    assert sim.stop_distance is None
    sim.stop_distance = 5.0
    assert sim.stop_distance == 5.0
    # Coasting straight at the target at 1 m/s from 10 m: inside 5 m just after t = 5 s.
    start = ([10.0, 0.0, 0.0] + IDENTITY_QUAT, [-1.0, 0, 0, 0, 0, 0])
    sim.reset(*start)
    out = sim.run(20.0)
    assert out["stop"] == "target_distance"
    assert 5.0 <= sim.t <= 5.0 + 0.011
    assert np.linalg.norm(sim.q[:3]) < 5.0
    n = len(out["t"])
    assert n == round(sim.t / 0.01) + 1  # every step recorded, the stopping one last
    assert out["t"][-1] == sim.t and np.linalg.norm(out["q"][-2, :3]) >= 5.0
    assert out["q"].shape == (n, 7) and out["momentum"].shape == (n, 6)

    # With sparse recording the run still stops at the same step; the recording ends at the
    # last recorded step before it.
    sim.reset(*start)
    out = sim.run(20.0, record_every=100)
    assert out["stop"] == "target_distance"
    assert 5.0 <= sim.t <= 5.0 + 0.011
    np.testing.assert_allclose(out["t"], np.arange(6.0), atol=1e-9)

    sim.stop_distance = None
    sim.reset(*start)
    assert sim.run(20.0, record_every=100)["stop"] == "duration"


def test_stop_non_finite():
    # A 1 kg body under a force near the float64 limit with a tiny step: every RK4 stage stays
    # finite (positions ~1e-13 m), but the velocity update's k1 + 2 k2 + 2 k3 + k4 overflows.
    light = cfsr.Robot.from_urdf_string(one_body_urdf(1.0, 1.0, 1.0, 1.0))
    sim = cfsr.Simulator(light, dt=1e-160)
    out = sim.run(1e-159, control=[1.0e308, 0, 0, 0, 0, 0])
    assert out["stop"] == "non_finite"
    assert sim.v[0] == np.inf and np.all(np.isfinite(sim.q))
    assert out["t"].shape == (1,)  # only the initial state is recorded


def test_run_reports_applied_tau_and_inertial_states(servicer):
    env = cfsr.Environment(orbit=cfsr.Orbit.circular(altitude=500e3), relative_gravity="nonlinear")
    sim = cfsr.Simulator(servicer, environment=env, dt=0.05)
    q = servicer.neutral()
    q[:3] = [5.0, -3.0, 1.0]
    sim.reset(q)
    out = sim.run(1.0, control=lambda t, q, v: np.full(servicer.nv, 0.1 + t), record_every=5)
    n = out["t"].shape[0]
    assert out["tau"].shape == (n, servicer.nv)
    np.testing.assert_allclose(out["tau"][:, 0], 0.1 + out["t"], rtol=0, atol=1e-15)
    assert out["base_position_eci"].shape == (n, 3) and out["base_velocity_eci"].shape == (n, 3)
    state = env.orbit.state(out["t"][-1])
    expected = state["position_eci"] + state["lvlh_to_eci"] @ out["q"][-1, :3]
    np.testing.assert_allclose(out["base_position_eci"][-1], expected, rtol=0, atol=1e-6)
    free = cfsr.Simulator(servicer, dt=0.05).run(0.1)
    assert "base_position_eci" not in free and free["tau"].shape == (3, servicer.nv)


# ---------------------------------------------------------------------------------------------
# J2, drag, SRP, disturbance reports, Jacobi integral


def test_perturbation_models_and_their_reports(block):
    orbit = cfsr.Orbit.keplerian(a=6378137.0 + 450e3, e=0.001, i=0.9, raan=0.2, argp=0.1, nu=0.3)
    env = cfsr.Environment(
        orbit,
        j2=True,
        drag={"cd": 2.2, "area_m2": 4.0, "center_of_pressure_b_m": [0.3, 0.0, 0.0],
              "target_ballistic_coefficient_m2_per_kg": 0.01},
        srp={"cr": 1.5, "area_m2": 4.0, "sun_direction_eci": [0.0, 2.0, 0.0], "target_area_to_mass_m2_per_kg": 0.01},
    )
    assert env.j2 and "Drag" in repr(env) and "SolarRadiation" in repr(env)
    # A perturbed target: the orbit plane turns (Omega_x != 0), and its acceleration is not
    # Keplerian any more (J2 ~ 1e-2 m/s^2).
    s = env.target_state(100.0)
    assert abs(s["omega"][0]) > 1e-9
    keplerian = -3.986004418e14 * s["position_eci"] / np.linalg.norm(s["position_eci"]) ** 3
    assert 1e-3 < np.linalg.norm(s["acceleration_eci"] - keplerian) < 1e-1
    sim = cfsr.Simulator(block, environment=env, dt=0.5)
    sim.reset([5.0, -3.0, 1.0] + IDENTITY_QUAT)
    out = sim.run(10.0, record_every=4)
    n = out["t"].shape[0]
    assert set(out["disturbances"]) == {"relative_gravity", "gravity_gradient", "j2", "drag", "srp"}
    for wrench in out["disturbances"].values():
        assert wrench.shape == (n, 6) and np.all(np.isfinite(wrench))
    # Drag: the chaser's own drag (~1e-4 N) minus 120 kg x the target's drag acceleration; SRP:
    # P Cr A = 2.7e-5 N minus the target's share; J2 difference ~ 1e-7 m/s^2 x 120 kg at 6 m.
    assert 1e-6 < np.linalg.norm(out["disturbances"]["drag"][0, :3]) < 1e-3
    assert 1e-7 < np.linalg.norm(out["disturbances"]["srp"][0, :3]) < 1e-3
    assert 1e-7 < np.linalg.norm(out["disturbances"]["j2"][0, :3]) < 1e-4
    assert "jacobi_integral" not in out  # not defined for a perturbed, non-circular target
    np.testing.assert_allclose(
        out["target_position_eci"][-1], env.target_state(out["t"][-1])["position_eci"], rtol=0, atol=1e-6
    )
    with pytest.raises(ValueError, match="unknown key `environment.drag.cdd`"):
        cfsr.Environment(orbit, drag={"cdd": 2.0})
    with pytest.raises(ValueError, match="`environment.srp.area_m2` = \"big\": expected a number"):
        cfsr.Environment(orbit, srp={"area_m2": "big"})
    with pytest.raises(ValueError, match="`environment.drag.scale_height_m` = -1: expected"):
        cfsr.Environment(orbit, drag={"scale_height_m": -1.0})
    with pytest.raises(ValueError, match="solar radiation sun direction"):
        cfsr.Environment(orbit, srp={"sun_direction_eci": [0.0, 0.0, 0.0]})
    # The names without units still work, with a warning, and describe the same environment.
    with pytest.warns(DeprecationWarning) as caught:
        old = cfsr.Environment(orbit, drag={"area": 4.0, "rho0": 1e-12})
    assert [str(w.message) for w in caught] == [
        "drag key `area` is deprecated: use `area_m2`",
        "drag key `rho0` is deprecated: use `rho0_kg_per_m3`",
    ]
    assert all(w.filename == __file__ for w in caught)  # attributed to the caller
    assert repr(old) == repr(cfsr.Environment(orbit, drag={"area_m2": 4.0, "rho0_kg_per_m3": 1e-12}))
    with pytest.raises(ValueError, match="give `area_m2` or its old name `area`, not both"):
        cfsr.Environment(orbit, drag={"area": 4.0, "area_m2": 4.0})


def test_jacobi_integral_is_reported_and_conserved(block):
    # T7 (docs/verification.md#t7): circular orbit, linear gravity and gravity gradient, zero input: a
    # tumbling block drifting relative to the target exchanges energy with the orbit.
    env = cfsr.Environment(cfsr.Orbit.circular(altitude=500e3), relative_gravity="linear", gravity_gradient=True)
    sim = cfsr.Simulator(block, environment=env, dt=0.1)
    sim.reset([4.0, -6.0, 2.0] + IDENTITY_QUAT, [0.01, -0.02, 0.005, 0.01, 0.02, -0.03])
    out = sim.run(600.0, record_every=100)
    jacobi = out["jacobi_integral"]
    assert jacobi.shape == out["t"].shape
    ke_variation = np.ptp(out["kinetic_energy"])
    assert ke_variation > 1e-3
    assert np.ptp(jacobi) < 1e-8 * ke_variation
