"""Reaction wheels against Basilisk 2.12 (docs/actuators.md#verification).

A rigid hub with four balanced wheels in a pyramid, in free space, from an initial tumble and
initial wheel speeds, under the same piecewise-constant motor torques (held over each 0.1 s
step): Basilisk's ``spacecraft`` with a ``reactionWheelStateEffector`` (``BalancedWheels``,
integrated by its RK4; tests/python/basilisk_wheels.py, run in Basilisk's own venv
``.venv-bsk`` or ``$CFSR_BSK_PYTHON``) against cfsr's ``Robot.with_reaction_wheels`` in
``Simulator`` (RK4).

With ``BalancedWheels`` Basilisk's hub inertia plays the part of cfsr's locked-rotor base
inertia: the wheels' spin inertia enters through their states only (a single wheel spinning up
on the hub gives ``ω = −u t / (I_hub − Js)``), so cfsr's base takes the hub's mass properties
unchanged. Both integrate the same equations with RK4 at the same step: the hub angular velocity
and the wheel speeds agree to rounding, the attitude (Basilisk's MRPs, cfsr's quaternion) to
RK4's truncation error.
"""

import json
import math
import os
import pathlib
import subprocess

import numpy as np

import cfsr

ROOT = pathlib.Path(__file__).resolve().parents[2]
DT = 0.1
STEPS = 300
HUB_MASS = 300.0
HUB_INERTIA = [[40.0, 0.0, 0.0], [0.0, 45.0, 0.0], [0.0, 0.0, 50.0]]
JS = 0.15
MAX_TORQUE = 0.2
MAX_SPEED_RPM = 6000.0
OMEGA0_B = [0.01, -0.02, 0.015]
WHEEL_SPEEDS0_RPM = [100.0, -50.0, 30.0, 0.0]
RPM = 2.0 * math.pi / 60.0


def pyramid():
    s, c = 1.0 / math.sqrt(3.0), math.sqrt(2.0 / 3.0)
    return [[c * math.cos(a), c * math.sin(a), s] for a in np.radians([0.0, 90.0, 180.0, 270.0])]


def command(k):
    """Motor torques (N m) held over step k."""
    t = k * DT
    return [0.15 * math.sin(0.05 * t + w) for w in range(4)]


def fly_basilisk():
    python = os.environ.get("CFSR_BSK_PYTHON", str(ROOT / ".venv-bsk" / "bin" / "python"))
    case = {
        "dt": DT,
        "hub_mass": HUB_MASS,
        "hub_inertia": HUB_INERTIA,
        "omega0_b": OMEGA0_B,
        "wheels": [
            {"axis": a, "js": JS, "speed0_rpm": s, "max_torque": MAX_TORQUE, "max_speed_rpm": MAX_SPEED_RPM}
            for a, s in zip(pyramid(), WHEEL_SPEEDS0_RPM)
        ],
        "commands": [command(k) for k in range(STEPS)],
    }
    script = ROOT / "tests" / "python" / "basilisk_wheels.py"
    done = subprocess.run([python, str(script)], input=json.dumps(case), capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    return np.array(out["omega_BN_B"]), np.array(out["sigma_BN"]), np.array(out["wheel_speeds"])


def mrp_to_quaternion_wxyz(s):
    """Basilisk's MRP sigma_BN → the Euler parameters [w, x, y, z] (Schaub & Junkins)."""
    s = np.asarray(s)
    n2 = float(s @ s)
    return np.concatenate([[(1.0 - n2) / (1.0 + n2)], 2.0 * s / (1.0 + n2)])


def cfsr_robot():
    i = HUB_INERTIA
    urdf = f"""<robot name="hub"><link name="hub"><inertial><origin xyz="0 0 0"/><mass value="{HUB_MASS!r}"/>
      <inertia ixx="{i[0][0]!r}" ixy="{i[0][1]!r}" ixz="{i[0][2]!r}" iyy="{i[1][1]!r}" iyz="{i[1][2]!r}" izz="{i[2][2]!r}"/>
      </inertial></link></robot>"""
    wheels = [{"axis": a, "inertia": JS, "max_torque": MAX_TORQUE, "max_speed": MAX_SPEED_RPM * RPM} for a in pyramid()]
    return cfsr.Robot.from_urdf_string(urdf).with_reaction_wheels(wheels)


def fly_cfsr(robot):
    sim = cfsr.Simulator(robot, None, dt=DT)
    q0 = np.zeros(robot.nq)
    q0[6] = 1.0
    v0 = np.zeros(robot.nv)
    v0[3:6] = OMEGA0_B
    v0[6:] = np.array(WHEEL_SPEEDS0_RPM) * RPM
    sim.reset(q0, v0)
    omega, quaternion, speeds = [], [], []
    for k in range(STEPS):
        tau, limited = robot.reaction_wheel_torques(sim.v, command(k))
        assert not limited
        sim.step(tau)
        omega.append(sim.v[3:6].copy())
        quaternion.append(sim.q[3:7].copy())
        speeds.append(sim.v[6:].copy())
    return np.array(omega), np.array(quaternion), np.array(speeds)


def test_wheels_on_a_rigid_hub_match_basilisk():
    omega_bsk, sigma_bsk, speeds_bsk = fly_basilisk()
    omega, quaternion, speeds = fly_cfsr(cfsr_robot())
    assert omega_bsk.shape == omega.shape and speeds_bsk.shape == speeds.shape
    d_omega = np.abs(omega - omega_bsk).max()
    d_speed = np.abs(speeds - speeds_bsk).max()
    # Attitude: the rotation between Basilisk's attitude and cfsr's quaternion (x, y, z, w),
    # 2 |vec(q_bsk* ⊗ q)|, accurate for small angles.
    angle = 0.0
    for s, q in zip(sigma_bsk, quaternion):
        w0, x0, y0, z0 = mrp_to_quaternion_wxyz(s)
        x1, y1, z1, w1 = q
        relative = np.array(
            [
                w0 * x1 - x0 * w1 - y0 * z1 + z0 * y1,
                w0 * y1 + x0 * z1 - y0 * w1 - z0 * x1,
                w0 * z1 - x0 * y1 + y0 * x1 - z0 * w1,
            ]
        )
        angle = max(angle, 2.0 * np.linalg.norm(relative))
    print(f"\nhub rate {d_omega:.1e} rad/s, wheel speeds {d_speed:.1e} rad/s, attitude {angle:.1e} rad")
    # The wheels spun up and down by tens of rad/s, the hub turned by radians.
    assert np.abs(speeds[-1] - speeds[0]).max() > 5.0
    assert d_omega < 1e-13 and d_speed < 1e-11 and angle < 1e-9, (d_omega, d_speed, angle)
