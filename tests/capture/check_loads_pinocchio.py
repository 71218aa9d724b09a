"""The arm loads of the free-target capture, checked independently with Pinocchio.

Flies a variant of the built-in `capture-detumble` (binary in CFSR_BIN) with the environment off
(`[environment] enabled = false`: free space, an inertial reference frame, no orbital or
gravity-gradient forces, docs/scenario.md), one logged sample per step and a run that ends 3 s
after rigidification, then rebuilds every logged arm reaction
(`arm_reaction_force_B_*`, `arm_reaction_torque_B_*`: the wrench the arm exerts on the base,
moment about the base origin, base axes, docs/cli.md#run-outputs) with Pinocchio:

* the servicer: `cfsr export-urdf` (the built-in robot of an empty `[robot]`) loaded on a
  free-flyer root; cfsr's `q`, `v`, `tau` are Pinocchio's free-flyer layout
  (docs/model.md#state-layout);
* the stack: the same plus the target (`[target]` mass and inertia about its CoM, target axes)
  on the end-effector frame's body, at the end effector → target placement of the first rigid
  sample (Pinocchio's forward kinematics of the servicer and the logged `target_r_T`,
  `target_q_TL`), docs/capture.md#rigidification.

For each sample before contact (servicer), during the compliant grasp (servicer, with the
logged grasp wrench `grasp_force_T_*`, `grasp_torque_T_*` reversed on the end-effector body at the
end-effector origin, docs/capture.md#compliant-grasp) and from rigidification on (stack) the
realised acceleration is `a = aba(q, v, tau, fext)` with the logged `tau` (after saturation), then
`rnea(q, v, a, fext)`; the reaction is minus the spatial force that the arm's first joint(s)
transmit to their child, moved to the base origin in base axes (`liMi[j].act(f[j])`). It must
equal the logged one, and the RNEA must give back `tau`.

The sample with the largest reaction force after the grasp is broken down body by body:
`f_i = I_i a_i + v_i x* (I_i v_i)` of each body of the arm subtree (the target on its own),
moved to the base origin; the reaction is minus their sum. `pytest -s` prints the table, with
the joint torques and the base wrench against their limits; the assertion messages carry it.
"""

import json
import os
import re
import subprocess
import tomllib

import numpy as np
import pandas as pd
import pinocchio as pin
import pytest

BIN = os.environ.get("CFSR_BIN", "target/release/cfsr")
AFTER_RIGID_S = 3.0  # how long the variant flies the rigid stack
REL_TOL = 1e-6  # of the peak of the phase, per component
ABS_TOL = 1e-6  # N, N m

# The target is logged at full precision; its pose relative to the end effector is constant from
# the rigid sample on to rounding, and changes by far more than this during the compliant grasp.
RIGID_POSE_TOL = 1e-9


def set_key(toml: str, section: str, key: str, value: str) -> str:
    """`toml` with `key = value` in `[section]` (the key printed by `cfsr scenario`)."""
    pattern = re.compile(rf"(^\[{re.escape(section)}\]\n(?:(?!\[).*\n)*?){re.escape(key)} = .*$", re.MULTILINE)
    out, n = pattern.subn(lambda m: f"{m.group(1)}{key} = {value}", toml, count=1)
    assert n == 1, f"no `{key}` in [{section}] of the printed scenario"
    return out


def columns(series, names):
    return series[names].to_numpy(dtype=float)


def quat_xyzw(q):
    """Pinocchio rotation of a Hamilton quaternion (x, y, z, w)."""
    x, y, z, w = q
    return pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()


def reaction_of(model, data, first_joints, q, v, tau, fext=None):
    """Realised acceleration, RNEA of it, and the arm's reaction on the base [F; M_O] (base axes)."""
    a = (pin.aba(model, data, q, v, tau) if fext is None else pin.aba(model, data, q, v, tau, fext)).copy()
    tau_back = (pin.rnea(model, data, q, v, a) if fext is None else pin.rnea(model, data, q, v, a, fext)).copy()
    f = pin.Force.Zero()
    for j in first_joints:
        f -= data.liMi[j].act(data.f[j])  # force of parent on joint j's subtree, in the parent's (base) frame
    return np.r_[f.linear, f.angular], tau_back, a


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    d = tmp_path_factory.mktemp("loads")
    printed = subprocess.run([BIN, "scenario", "capture-detumble"], check=True, capture_output=True, text=True).stdout
    base = tomllib.loads(printed)
    assert base["robot"] == {}, "the scenario no longer flies the built-in robot"
    cap = base["capture"]
    t_rigid = cap["close_time"] + cap["rigid_after"]
    toml = set_key(printed, "environment", "enabled", "false")
    toml = set_key(toml, "simulation", "duration", repr(t_rigid + AFTER_RIGID_S))
    toml = set_key(toml, "simulation", "log_every", "1")
    scenario = tomllib.loads(toml)
    assert scenario["environment"]["enabled"] is False and scenario["simulation"]["log_every"] == 1
    path = d / "capture_free_space.toml"
    path.write_text(toml)
    series_path, summary_path = d / "series.parquet", d / "summary.json"
    cmd = [BIN, "run", str(path), "--quiet", "--mcap", str(d / "run.mcap")]
    subprocess.run(cmd + ["--series", str(series_path), "--summary", str(summary_path)], check=True, capture_output=True)
    urdf = d / "servicer.urdf"
    subprocess.run([BIN, "export-urdf", "-o", str(urdf)], check=True, capture_output=True)
    summary = json.loads(summary_path.read_text())
    assert summary["capture_outcome"] == "captured", summary
    return {
        "scenario": scenario,
        "series": pd.read_parquet(series_path),
        "summary": summary,
        "urdf": urdf.read_text(),
        "mcap": d / "run.mcap",
    }


@pytest.fixture(scope="module")
def check(flight):
    """Pinocchio's reactions for every sample, phase by phase, and the breakdown at the peak."""
    sc, s, summary = flight["scenario"], flight["series"], flight["summary"]
    # Only the kinematic tree and the inertials are needed: `package://` meshes are not read.
    servicer = pin.buildModelFromXML(flight["urdf"], pin.JointModelFreeFlyer())
    servicer.gravity.setZero()
    joints = [servicer.names[j] for j in range(2, servicer.njoints)]
    assert all(servicer.joints[j].nq == 1 for j in range(2, servicer.njoints)), "revolute/prismatic joints only"
    q = columns(
        s, [f"base_r_T_{a}_m" for a in "xyz"] + [f"base_q_TB_{a}" for a in "xyzw"] + [f"joint_{n}_rad" for n in joints]
    )
    v = columns(
        s,
        [f"base_v_B_{a}_mps" for a in "xyz"]
        + [f"base_w_B_{a}_radps" for a in "xyz"]
        + [f"joint_{n}_rate_radps" for n in joints],
    )
    tau = columns(
        s,
        [f"base_force_B_{a}_N" for a in "xyz"]
        + [f"base_torque_B_{a}_Nm" for a in "xyz"]
        + [f"joint_{n}_torque_Nm" for n in joints],
    )
    logged = columns(s, [f"arm_reaction_force_B_{a}_N" for a in "xyz"] + [f"arm_reaction_torque_B_{a}_Nm" for a in "xyz"])
    grasp = columns(s, [f"grasp_force_T_{a}_N" for a in "xyz"] + [f"grasp_torque_T_{a}_Nm" for a in "xyz"])
    r_target = columns(s, [f"target_r_T_{a}_m" for a in "xyz"])
    q_target = columns(s, [f"target_q_TL_{a}" for a in "xyzw"])
    t = s["t_s"].to_numpy(dtype=float)
    dt = sc["simulation"]["dt"]

    ee_name = sc["robot"].get("end_effector", "end_effector")
    ee_frame = servicer.frames[servicer.getFrameId(ee_name)]
    ee_joint = ee_frame.parentJoint
    first = [j for j in range(2, servicer.njoints) if servicer.parents[j] == 1]
    subtree = sorted({k for j in first for k in servicer.subtrees[j]})

    # Phases. Contact (the grasp engaging) at capture_time_s; rigid after capture.rigid_after.
    t_contact = summary["capture_time_s"]
    t_rigid = t_contact + sc["capture"]["rigid_after"]
    eps = 1e-6 * dt
    pre = np.nonzero(t < t_contact - eps)[0]
    compliant = np.nonzero((t >= t_contact - eps) & (t < t_rigid - eps))[0]
    rigid = np.nonzero(t >= t_rigid - eps)[0]

    sdata = servicer.createData()

    def ee_to_target(i):
        """Placement of the target (CoM, target axes) in the end-effector frame at sample i."""
        pin.framesForwardKinematics(servicer, sdata, q[i])
        o_target = pin.SE3(quat_xyzw(q_target[i]), r_target[i])
        return sdata.oMf[servicer.getFrameId(ee_name)].inverse() * o_target

    x_ee_target = ee_to_target(rigid[0])
    drift = np.array([np.abs(ee_to_target(i).homogeneous - x_ee_target.homogeneous).max() for i in rigid])
    drift_before = np.abs(ee_to_target(rigid[0] - 1).homogeneous - x_ee_target.homogeneous).max()

    tg = sc["target"]
    ixx, iyy, izz = tg["inertia"]
    ixy, ixz, iyz = tg["inertia_products"]
    inertia_c = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    target_inertia = pin.Inertia(tg["mass"], np.zeros(3), inertia_c)
    x_joint_target = ee_frame.placement * x_ee_target  # in the end-effector body's joint frame
    stack = servicer.copy()
    stack.appendBodyToJoint(ee_joint, target_inertia, x_joint_target)
    stack.addBodyFrame("target", ee_joint, x_joint_target, servicer.getFrameId(ee_name))
    stack.gravity.setZero()
    kdata = stack.createData()

    ee_id = servicer.getFrameId(ee_name)

    def grasp_fext(i):
        """The logged grasp wrench at sample i, reversed, on the end-effector body (its joint frame)."""
        force, torque = grasp[i, :3], grasp[i, 3:]
        pin.framesForwardKinematics(servicer, sdata, q[i])
        point = sdata.oMf[ee_id].translation
        on_ee = pin.Force(-force, np.cross(point, -force) - torque)  # about the reference origin
        fext = [pin.Force.Zero() for _ in range(servicer.njoints)]
        fext[ee_joint] = sdata.oMi[ee_joint].actInv(on_ee)
        return pin.StdVec_Force(fext)

    def phase(model, data, rows, with_grasp=False):
        out = np.empty((len(rows), 6))
        tau_err = np.empty(len(rows))
        for k, i in enumerate(rows):
            fext = grasp_fext(i) if with_grasp else None
            out[k], tau_back, _ = reaction_of(model, data, first, q[i], v[i], tau[i], fext)
            tau_err[k] = np.abs(tau_back - tau[i]).max()
        return out, tau_err

    pin_pre, tau_err_pre = phase(servicer, sdata, pre)
    pin_rigid, tau_err_rigid = phase(stack, kdata, rigid)
    pin_compliant, tau_err_compliant = phase(servicer, sdata, compliant, with_grasp=True)
    pin_compliant_plain, _ = phase(servicer, sdata, compliant)
    # Which model applies at the rigid instant: the servicer alone is far off there.
    servicer_at_rigid = np.abs(phase(servicer, sdata, rigid[:1])[0][0] - logged[rigid[0]]).max()

    # The breakdown at the largest reaction force after the grasp.
    after = np.r_[compliant, rigid]
    force_norm = np.linalg.norm(logged[:, :3], axis=1)
    peak = after[np.argmax(force_norm[after])]
    in_stack = t[peak] >= t_rigid - eps
    model, data = (stack, kdata) if in_stack else (servicer, sdata)
    fext_peak = None if in_stack else grasp_fext(peak)
    total, _, accel = reaction_of(model, data, first, q[peak], v[peak], tau[peak], fext_peak)
    # Placements from their own forward kinematics: Pinocchio's RNEA updates liMi, not oMi.
    placements = model.createData()
    pin.forwardKinematics(model, placements, q[peak])
    base_x = placements.oMi[1]
    rows = []  # (name, mass, contribution [F; M], |I a| part, |v x* I v| part, |a_com|, |alpha|)

    def body_row(name, j, inertia):
        vj, aj = data.v[j], data.a[j]
        inertial, gyro = inertia * aj, vj.cross(inertia * vj)
        to_base = base_x.actInv(placements.oMi[j])
        f = to_base.act(inertial + gyro)
        c = inertia.lever
        a_com = aj.linear + np.cross(aj.angular, c) + np.cross(vj.angular, vj.linear + np.cross(vj.angular, c))
        parts = [np.linalg.norm(to_base.act(p).linear) for p in (inertial, gyro)]
        contribution = -np.r_[f.linear, f.angular]
        rows.append((name, inertia.mass, contribution, parts, np.linalg.norm(a_com), np.linalg.norm(aj.angular)))
        return contribution

    parts_sum = np.zeros(6)
    for j in subtree:
        parts_sum += body_row(servicer.names[j].replace("joint", "link"), j, servicer.inertias[j])
    if in_stack:
        parts_sum += body_row("target", ee_joint, x_joint_target.act(target_inertia))

    limits = sc["limits"]
    effort = np.array(servicer.effortLimit[6:])
    joint_limit = np.minimum(effort, limits.get("joint_torque", np.inf))
    f_base, n_base = np.linalg.norm(tau[peak, :3]), np.linalg.norm(tau[peak, 3:6])
    lines = [
        f"free-body breakdown of the arm's reaction on the base at t = {t[peak]:.3f} s "
        f"({'rigid stack' if in_stack else 'compliant grasp, servicer with the grasp wrench on the end effector'}; "
        f"contact {t_contact:.3f} s, rigid {t_rigid:.3f} s)",
        "contribution_i = -(I_i a_i + v_i x* I_i v_i) at the base origin, base axes; the reaction is their sum",
        f"{'body':<11}{'kg':>7}  {'Fx':>9}{'Fy':>9}{'Fz':>9}{'|F|':>9}   {'Mx':>9}{'My':>9}{'Mz':>9}{'|M|':>9}"
        f"   {'|Ia|':>8}{'|vxIv|':>8}{'|a_com|':>9}{'|alpha|':>9}",
    ]

    def fmt(name, mass, w, extra=""):
        return (
            f"{name:<11}{mass:>7.1f}  {w[0]:>9.3f}{w[1]:>9.3f}{w[2]:>9.3f}{np.linalg.norm(w[:3]):>9.3f}   "
            f"{w[3]:>9.3f}{w[4]:>9.3f}{w[5]:>9.3f}{np.linalg.norm(w[3:]):>9.3f}{extra}"
        )

    for name, mass, w, parts, a_com, alpha in rows:
        lines.append(fmt(name, mass, w, f"   {parts[0]:>8.3f}{parts[1]:>8.3f}{a_com:>9.4f}{alpha:>9.4f}"))
    lines.append(fmt("sum", sum(r[1] for r in rows), parts_sum))
    lines.append(fmt("Pinocchio", sum(r[1] for r in rows), total))
    lines.append(fmt("cfsr", sum(r[1] for r in rows), logged[peak]))
    lines.append("(|Ia|, |vxIv|: force norms of the two parts, N; |a_com| m/s^2, |alpha| rad/s^2 of each body)")
    lines.append(
        f"base wrench: force {np.round(tau[peak, :3], 4)} N, |F| = {f_base:.4f} N (limit {limits['base_force']} N"
        f"{', saturated' if f_base >= limits['base_force'] * (1 - 1e-9) else ''}); torque {np.round(tau[peak, 3:6], 4)} N m, "
        f"|n| = {n_base:.4f} N m (limit {limits['base_torque']} N m"
        f"{', saturated' if n_base >= limits['base_torque'] * (1 - 1e-9) else ''})"
    )
    for k, name in enumerate(joints):
        sat = abs(tau[peak, 6 + k]) >= joint_limit[k] * (1 - 1e-9)
        lines.append(
            f"  {name}: {tau[peak, 6 + k]:>10.4f} N m (limit {joint_limit[k]:g}{', saturated' if sat else ''}), "
            f"rate {v[peak, 6 + k]:>9.5f} rad/s, accel {accel[6 + k]:>9.5f} rad/s^2"
        )
    lines.append(
        f"series `saturated` = {bool(s['saturated'].iloc[peak])}; base accel [lin; ang] (base axes) = "
        f"{np.round(accel[:6], 5)}"
    )

    return {
        "t": t,
        "pre": pre,
        "rigid": rigid,
        "compliant": compliant,
        "t_rigid": t_rigid,
        "logged": logged,
        "pin_pre": pin_pre,
        "pin_rigid": pin_rigid,
        "tau": tau,
        "tau_err_pre": tau_err_pre,
        "tau_err_rigid": tau_err_rigid,
        "drift": drift,
        "drift_before": drift_before,
        "servicer_at_rigid": servicer_at_rigid,
        "pin_compliant": pin_compliant,
        "pin_compliant_plain": pin_compliant_plain,
        "tau_err_compliant": tau_err_compliant,
        "grasp": grasp,
        "x_ee_target": x_ee_target,
        "parts_sum": parts_sum,
        "total": total,
        "peak": peak,
        "breakdown": "\n".join(lines),
    }


def tolerance(values):
    return max(ABS_TOL, REL_TOL * np.abs(values).max())


def test_the_rigid_instant_is_in_the_log(check):
    """From the sample at contact + rigid_after on, the target is fixed to the end effector, and
    that sample's reaction is the stack's, not the servicer's (nor the one before the stack's)."""
    c = check
    assert c["t"][c["rigid"][0]] == pytest.approx(c["t_rigid"], abs=1e-9)
    drift = c["drift"].max()
    assert drift < RIGID_POSE_TOL, f"the target moves relative to the end effector once rigid: {drift:.3e}"
    assert c["drift_before"] > 1e3 * RIGID_POSE_TOL, "the last compliant sample is already rigid"
    assert len(c["pre"]) > 1000 and len(c["rigid"]) > 100
    first_rigid = c["servicer_at_rigid"]
    print(f"\nat t = {c['t_rigid']:.3f} s the servicer model is off by {first_rigid:.3f}")
    assert first_rigid > 1e3 * tolerance(c["pin_rigid"]), "the rigid sample does not tell servicer and stack apart"


def test_servicer_reaction_before_contact_matches_pinocchio(check):
    c = check
    ref, got = c["pin_pre"], c["logged"][c["pre"]]
    err = np.abs(ref - got)
    k = err.argmax() // 6
    print(f"\nservicer, {len(ref)} samples before contact: max |cfsr - Pinocchio| = {err.max():.3e} "
          f"(peak {np.abs(ref).max():.3f}), |RNEA(ABA(tau)) - tau| <= {c['tau_err_pre'].max():.2e}")
    where = f"at t = {c['t'][c['pre'][k]]:.3f}: cfsr {got[k]} vs Pinocchio {ref[k]}"
    assert err.max() <= tolerance(ref), where
    assert c["tau_err_pre"].max() <= 1e-9 * max(1.0, np.abs(c["tau"][c["pre"]]).max())


def test_stack_reaction_after_rigidification_matches_pinocchio(check):
    c = check
    ref, got = c["pin_rigid"], c["logged"][c["rigid"]]
    err = np.abs(ref - got)
    k = err.argmax() // 6
    print(f"\nstack, {len(ref)} samples from t = {c['t'][c['rigid'][0]]:.3f} s: max |cfsr - Pinocchio| = "
          f"{err.max():.3e} (peak {np.abs(ref).max():.3f}), |RNEA(ABA(tau)) - tau| <= {c['tau_err_rigid'].max():.2e}\n"
          f"end effector -> target placement:\n{c['x_ee_target']}")
    context = f"\n{c['breakdown']}"
    where = f"at t = {c['t'][c['rigid'][k]]:.3f}: cfsr {got[k]} vs Pinocchio {ref[k]}"
    assert err.max() <= tolerance(ref), where + context
    tau_scale = max(1.0, np.abs(c["tau"][c["rigid"]]).max())
    assert c["tau_err_rigid"].max() <= 1e-9 * tau_scale, f"the stack's RNEA does not give tau back{context}"


def test_free_body_breakdown_at_the_peak(check):
    c = check
    print("\n" + c["breakdown"])
    context = f"\n{c['breakdown']}"
    scale = max(1.0, np.abs(c["total"]).max())
    assert np.abs(c["parts_sum"] - c["total"]).max() <= 1e-9 * scale, f"bodies do not add up to the reaction{context}"
    at_peak = np.abs(c["total"] - c["logged"][c["peak"]]).max()
    assert at_peak <= tolerance(c["total"]), f"cfsr differs at the peak{context}"


def test_compliant_reaction_with_the_grasp_wrench_matches_pinocchio(check):
    """During the compliant grasp the arm also carries the grasp wrench: with it on the end effector
    Pinocchio gives cfsr's reaction, at every sample up to the last one before rigidification."""
    c = check
    rows = c["compliant"]
    assert len(rows) > 100 and rows[-1] == c["rigid"][0] - 1
    grasp_force = np.linalg.norm(c["grasp"][rows, :3], axis=1)
    assert grasp_force.min() > 0.0 and np.abs(c["grasp"][c["pre"]]).max() == 0.0
    ref, got = c["pin_compliant"], c["logged"][rows]
    err = np.abs(ref - got)
    without = np.abs(c["pin_compliant_plain"] - got).max()
    k = err.argmax() // 6
    print(f"\ncompliant grasp, {len(rows)} samples (grasp force up to {grasp_force.max():.3f} N): max |cfsr - Pinocchio| "
          f"= {err.max():.3e} (peak {np.abs(ref).max():.3f}); without the grasp wrench {without:.3e}")
    assert err.max() <= tolerance(ref), f"at t = {c['t'][rows[k]]:.3f}: cfsr {got[k]} vs Pinocchio {ref[k]}"
    assert without > 1e3 * tolerance(ref), "the grasp wrench does not show in the reaction"
    assert c["tau_err_compliant"].max() <= 1e-9 * max(1.0, np.abs(c["tau"][rows]).max())
