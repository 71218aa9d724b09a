"""The free target in the MCAP log of the built-in capture-detumble scenario.

Runs `cfsr run --scenario capture-detumble --mcap X --summary Y --series Z.csv` (binary in
CFSR_BIN) and reads the log back with the `mcap` reader: the `target` and `grasp` frames on /tf,
the target's inertia box in the scene, the target pose against the `--series` table, the target
frame rigidly fixed to the end effector once captured (composed along /tf), and the grasp
wrench arrow during the compliant phase against `peak_grasp_force_n`.
"""

import csv
import json
import os
import subprocess
import tomllib
from collections import defaultdict

import numpy as np
import pytest
from mcap.reader import make_reader

BIN = os.environ.get("CFSR_BIN", "target/release/cfsr")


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


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The log and summary of one capture-detumble run."""
    d = tmp_path_factory.mktemp("capture")
    mcap, summary, table = d / "capture.mcap", d / "capture.json", d / "capture.csv"
    cmd = [BIN, "run", "--scenario", "capture-detumble", "--quiet", "--mcap", str(mcap), "--summary", str(summary)]
    subprocess.run(cmd + ["--series", str(table)], check=True, capture_output=True)
    tf = defaultdict(dict)  # log time -> child -> (parent, R, p)
    arrows, scene, metadata = {}, [], {}
    with open(mcap, "rb") as f:
        reader = make_reader(f)
        for m in reader.iter_metadata():
            metadata[m.name] = m.metadata
        for _, channel, message in reader.iter_messages(topics=["/tf", "/arrows", "/scene"]):
            msg = json.loads(message.data)
            if channel.topic == "/tf":
                for t in msg["transforms"]:
                    r, p = t["rotation"], t["translation"]
                    rot = quat_matrix(np.array([r["x"], r["y"], r["z"], r["w"]]))
                    tf[message.log_time][t["child_frame_id"]] = (t["parent_frame_id"], rot, np.array([p["x"], p["y"], p["z"]]))
            elif channel.topic == "/arrows":
                for e in msg["entities"]:
                    if e["id"] == "grasp_wrench":
                        arrows[message.log_time] = e
            else:
                scene.extend(msg["entities"])
    with open(summary) as f:
        s = json.load(f)
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    series = {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k not in ("mode", "saturated")}
    toml = subprocess.run([BIN, "scenario", "capture-detumble"], check=True, capture_output=True, text=True).stdout
    scenario = tomllib.loads(toml)
    return {
        "tf": tf,
        "arrows": arrows,
        "scene": scene,
        "metadata": metadata,
        "summary": s,
        "series": series,
        "scenario": scenario,
    }


def columns(series, *names):
    """The named columns of the series as an (n, len(names)) array."""
    return np.stack([series[n] for n in names], axis=1)


def pose_in_lvlh(frames, name):
    """(R, p) of frame `name` in `lvlh`, composed along the /tf tree."""
    rot, p = np.eye(3), np.zeros(3)
    while name != "lvlh":
        parent, r_pc, p_pc = frames[name]
        rot, p = r_pc @ rot, r_pc @ p + p_pc
        name = parent
    return rot, p


def test_target_and_grasp_frames_every_step(run):
    times = sorted(run["tf"])
    n = len(run["series"]["t_s"])
    assert len(times) == n
    for ns in times:
        frames = run["tf"][ns]
        assert frames["target"][0] == "lvlh" and frames["grasp"][0] == "target"


def test_target_pose_equals_the_series(run):
    series = run["series"]
    times = sorted(run["tf"])
    g = columns(series, "grasp_r_T_x_m", "grasp_r_T_y_m", "grasp_r_T_z_m")
    q = columns(series, "target_q_TL_x", "target_q_TL_y", "target_q_TL_z", "target_q_TL_w")
    moved = []
    for k, ns in enumerate(times):
        rot, p = pose_in_lvlh(run["tf"][ns], "target")
        assert np.abs(rot - quat_matrix(q[k])).max() < 1e-9
        # The grasp frame composed along lvlh -> target -> grasp lands on the series' grasp point.
        _, p_grasp = pose_in_lvlh(run["tf"][ns], "grasp")
        assert np.abs(p_grasp - g[k]).max() < 1e-9
        moved.append(p)
    assert np.ptp(np.array(moved), axis=0).max() > 1e-4, "the free target's CoM moves"


def test_target_fixed_to_the_end_effector_once_captured(run):
    s = run["summary"]
    t = run["series"]["t_s"]
    times = sorted(run["tf"])
    rigid_s = s["capture_time_s"] + run["scenario"]["capture"]["rigid_after"]
    rigid = [ns for k, ns in enumerate(times) if t[k] >= rigid_s - 1e-9]
    assert len(rigid) > 100
    rel = []
    for ns in rigid:
        r_ee, p_ee = pose_in_lvlh(run["tf"][ns], "end_effector")
        r_t, p_t = pose_in_lvlh(run["tf"][ns], "target")
        rel.append((r_ee.T @ r_t, r_ee.T @ (p_t - p_ee)))
    r0, p0 = rel[0]
    for r_rel, p_rel in rel:
        assert np.abs(p_rel - p0).max() < 1e-9
        assert np.abs(r_rel - r0).max() < 1e-9
    # During the compliant phase the relative pose still changes (the springs give).
    compliant = [ns for k, ns in enumerate(times) if s["capture_time_s"] <= t[k] < rigid_s - 1e-9]
    rel = [pose_in_lvlh(run["tf"][ns], "target")[1] - pose_in_lvlh(run["tf"][ns], "end_effector")[1] for ns in compliant]
    assert np.abs(rel[-1] - rel[0]).max() > 1e-3


def test_target_box_is_its_inertia_box(run):
    box = next(e for e in run["scene"] if e["id"] == "target")
    assert box["frame_id"] == "target"
    size = box["cubes"][0]["size"]
    target = run["scenario"]["target"]
    m, (ixx, iyy, izz) = target["mass"], target["inertia"]
    # Uniform box: I_xx = m (b² + c²) / 12, so a² = 6 (I_yy + I_zz − I_xx) / m.
    expected = [np.sqrt(6 * (iyy + izz - ixx) / m), np.sqrt(6 * (izz + ixx - iyy) / m), np.sqrt(6 * (ixx + iyy - izz) / m)]
    assert np.allclose([size["x"], size["y"], size["z"]], expected, rtol=1e-12)


def test_grasp_wrench_arrow_during_the_compliant_phase(run):
    s = run["summary"]
    t = run["series"]["t_s"]
    times = sorted(run["tf"])
    scale = float(run["metadata"]["cfsr"]["arrow_force_n_per_m"])
    engaged = {ns: e for ns, e in run["arrows"].items() if e["arrows"]}
    assert engaged, "no grasp arrow"
    steps = [times.index(ns) for ns in engaged]
    # Only while the compliant grasp holds: from the contact (its sample included) to the
    # rigidification (excluded).
    rigid_s = s["capture_time_s"] + run["scenario"]["capture"]["rigid_after"]
    assert s["capture_time_s"] == min(t[k] for k in steps) and max(t[k] for k in steps) < rigid_s - 1e-9
    dt = t[1] - t[0]
    assert len(steps) == round(run["scenario"]["capture"]["rigid_after"] / dt)
    peak = 0.0
    for e in engaged.values():
        f = float(next(kv["value"] for kv in e["metadata"] if kv["key"] == "force_n"))
        a = e["arrows"][0]
        assert a["shaft_length"] + a["head_length"] == pytest.approx(f / scale, abs=3e-6)
        peak = max(peak, f)
    # The summary's peak is over every substep of the compliant grasp, the arrows are the wrench
    # at each logged step's state: equal within what the substeps add (about 1 % here).
    assert peak <= s["peak_grasp_force_n"] * (1 + 1e-12)
    assert peak == pytest.approx(s["peak_grasp_force_n"], rel=0.02)
