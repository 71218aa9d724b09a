"""Checks an MCAP log written by cfsr (the file at $CFSR_MCAP) with the PyPI `mcap` reader
(zstd chunks through `zstandard`).

Schemas (foxglove.FrameTransforms, foxglove.SceneUpdate; schema encoding jsonschema, bodies
parse as JSON; message encoding json), topics, message counts (one FrameTransforms per /state
message, statistics = messages read), required fields present as the schema bodies list them,
unit quaternions, and the frame tree: every frame used by a transform or a scene entity
reaches `lvlh`, and the frames named in $CFSR_MCAP_FRAMES (comma-separated, default
`end_effector`) are in it. Then what makes the log compact and complete: size at most
$CFSR_MCAP_MAX_BYTES (default 3 000 000), zstd chunks, log times on the scenario's epoch
(parsed here with `datetime`), the `cfsr` metadata record and the attachments (the scenario
TOML equals `$CFSR_BIN scenario` or the file $CFSR_SCENARIO), the end-effector trail (keyframes
plus recent points) against the end effector composed along /tf, the wrench arrows against
the numeric /wrench topic, and the shipped Foxglove layout (foxglove/cfsr-run.json) naming
topics of this log. `test_mesh_urdf_logs_model_primitives` runs `$CFSR_BIN` on a scenario with
example-robot-data's UR5 (Collada visuals) and checks its embedded models and attachments.
Fails (never skips) when $CFSR_MCAP or $CFSR_BIN is missing.

Run: CFSR_MCAP=run.mcap CFSR_BIN=target/release/cfsr .venv/bin/python -m pytest tests/mission/check_mcap.py
"""

import base64
import json
import math
import os
import struct
import subprocess
import sys
import tomllib
from collections import Counter
from datetime import datetime
from pathlib import Path

import pytest
from mcap.reader import make_reader

REPO = Path(__file__).resolve().parents[2]
LAYOUT = REPO / "foxglove" / "cfsr-run.json"

ROOT = "lvlh"
TF_TOPIC = "/tf"
SCENE_TOPICS = ("/scene", "/markers", "/trail", "/arrows")


def _path():
    path = os.environ.get("CFSR_MCAP")
    if not path:
        pytest.fail("CFSR_MCAP is not set: point it at an MCAP file written by cfsr")
    if not os.path.isfile(path):
        pytest.fail(f"CFSR_MCAP={path} is not a file")
    return path


@pytest.fixture(scope="module")
def log():
    """Summary, channels by topic and every message (decoded JSON) by topic."""
    summary, messages, _, _ = _read(_path())
    channels = {c.topic: c for c in summary.channels.values()}
    return summary, channels, messages


def _read(path):
    """Summary, messages by topic (log time, decoded JSON), metadata records, attachments."""
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None, "no summary section: the file was not finished"
        messages = {}
        for _schema, channel, message in reader.iter_messages():
            messages.setdefault(channel.topic, []).append((message.log_time, json.loads(message.data)))
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        attachments = {a.name: a for a in reader.iter_attachments()}
    return summary, messages, metadata, attachments


@pytest.fixture(scope="module")
def extras():
    """Metadata records and attachments of $CFSR_MCAP."""
    _, _, metadata, attachments = _read(_path())
    return metadata, attachments


def _bin():
    path = os.environ.get("CFSR_BIN")
    if not path or not os.path.isfile(path):
        pytest.fail(f"CFSR_BIN={path!r} is not a file: point it at a cfsr binary")
    return path


def _schema(summary, channel):
    return summary.schemas[channel.schema_id]


def test_schemas_and_encodings(log):
    summary, channels, _ = log
    assert {TF_TOPIC, "/scene", "/state"} <= set(channels), sorted(channels)
    expected = {TF_TOPIC: "foxglove.FrameTransforms", "/scene": "foxglove.SceneUpdate"}
    for topic, channel in channels.items():
        schema = _schema(summary, channel)
        assert schema.encoding == "jsonschema", topic
        assert channel.message_encoding == "json", topic
        body = json.loads(schema.data)
        assert body["type"] == "object", topic
        if topic in expected:
            assert schema.name == expected[topic]
            assert body["title"] == expected[topic]


def test_message_counts(log):
    summary, channels, messages = log
    stats = summary.statistics
    counts = {topic: stats.channel_message_counts.get(c.id, 0) for topic, c in channels.items()}
    assert counts == {topic: len(messages.get(topic, [])) for topic in channels}
    assert counts[TF_TOPIC] == counts["/state"] > 0
    assert counts["/scene"] >= 1
    assert stats.message_count == sum(counts.values())
    times = [t for t, _ in messages[TF_TOPIC]]
    assert times == sorted(times) and len(set(times)) == len(times), "one transform message per step"


def _required(schema_body, *path):
    node = schema_body
    for key in path:
        node = node["items"] if key == "[]" else node["properties"][key]
    return node["required"]


def test_required_fields_present(log):
    summary, channels, messages = log
    tf_schema = json.loads(_schema(summary, channels[TF_TOPIC]).data)
    tf_fields = _required(tf_schema, "transforms", "[]")
    for _, msg in messages[TF_TOPIC]:
        for tf in msg["transforms"]:
            missing = set(tf_fields) - set(tf)
            assert not missing, missing
    for topic in SCENE_TOPICS:
        if topic not in channels:
            continue
        body = json.loads(_schema(summary, channels[topic]).data)
        entity_fields = _required(body, "entities", "[]")
        for _, msg in messages[topic]:
            assert set(_required(body)) <= set(msg)
            for e in msg["entities"]:
                missing = set(entity_fields) - set(e)
                assert not missing, (e["id"], missing)


def test_unit_quaternions(log):
    _, _, messages = log
    worst = 0.0
    for _, msg in messages[TF_TOPIC]:
        for tf in msg["transforms"]:
            r = tf["rotation"]
            worst = max(worst, abs(math.sqrt(r["x"] ** 2 + r["y"] ** 2 + r["z"] ** 2 + r["w"] ** 2) - 1.0))
    assert worst < 1e-9, worst


def _reaches_root(parents, frame):
    seen = set()
    while frame != ROOT:
        if frame in seen or frame not in parents:
            return False
        seen.add(frame)
        frame = parents[frame]
    return True


def test_frame_tree_complete(log):
    _, channels, messages = log
    scene_frames = {
        e["frame_id"] for topic in SCENE_TOPICS if topic in channels for _, m in messages[topic] for e in m["entities"]
    }
    first_tree = None
    for _, msg in messages[TF_TOPIC]:
        children = Counter(tf["child_frame_id"] for tf in msg["transforms"])
        assert max(children.values()) == 1, "a frame with two parents"
        parents = {tf["child_frame_id"]: tf["parent_frame_id"] for tf in msg["transforms"]}
        frames = set(parents) | set(parents.values()) | scene_frames
        unreachable = sorted(f for f in frames if not _reaches_root(parents, f))
        assert not unreachable, f"frames without a transform chain to {ROOT}: {unreachable}"
        if first_tree is None:
            first_tree = set(parents)
        assert set(parents) == first_tree, "every message carries the whole tree"
    required = {"target"} | {f for f in os.environ.get("CFSR_MCAP_FRAMES", "end_effector").split(",") if f}
    assert required <= first_tree, f"frames missing from the tree: {sorted(required - first_tree)}"
    first = messages[TF_TOPIC][0][1]["transforms"]
    roots = sorted(tf["child_frame_id"] for tf in first if tf["parent_frame_id"] == ROOT)
    assert len(roots) == 2 and "target" in roots, f"lvlh's children are the base and the target, got {roots}"


# --- compact and complete: size, compression, epoch, provenance, trail, arrows, layout, meshes ---


def _qmul(a, b):
    """Hamilton product of quaternions given as (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def _rotate(q, v):
    """v rotated by the unit quaternion q (x, y, z, w)."""
    x, y, z, _ = _qmul(_qmul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)


def _xyz(d):
    return (d["x"], d["y"], d["z"])


def _pose_in_root(tree, frame):
    """(translation, rotation) of `frame` in `lvlh`, composed along the transforms `tree`."""
    t, q = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)
    while frame != ROOT:
        parent, tc, qc = tree[frame]
        # parent_M_frame ∘ frame_M_x, applied from the leaf up.
        t = tuple(a + b for a, b in zip(_rotate(qc, t), tc))
        q = _qmul(qc, q)
        frame = parent
    return t, q


def _tree(msg):
    return {
        tf["child_frame_id"]: (
            tf["parent_frame_id"],
            _xyz(tf["translation"]),
            (tf["rotation"]["x"], tf["rotation"]["y"], tf["rotation"]["z"], tf["rotation"]["w"]),
        )
        for tf in msg["transforms"]
    }


def _epoch_ns(text):
    """Nanoseconds since 1970-01-01T00:00:00Z of an ISO 8601 UTC time (Python's own parser)."""
    d = datetime.fromisoformat(text) - datetime.fromisoformat("1970-01-01T00:00:00+00:00")
    return (d.days * 86_400 + d.seconds) * 10**9 + d.microseconds * 1000


def _norm(v):
    return math.sqrt(sum(x * x for x in v))


def _entity(msg, entity_id):
    found = [e for e in msg["entities"] if e["id"] == entity_id]
    assert len(found) == 1, (entity_id, [e["id"] for e in msg["entities"]])
    return found[0]


def test_log_is_compact_and_zstd_compressed(log):
    summary, _, _ = log
    size = os.path.getsize(_path())
    limit = int(os.environ.get("CFSR_MCAP_MAX_BYTES", "3000000"))
    assert size <= limit, f"{size} bytes > {limit}"
    assert summary.chunk_indexes, "no chunks"
    assert {c.compression for c in summary.chunk_indexes} == {"zstd"}


def test_times_are_on_the_scenario_epoch(log, extras):
    _, _, messages = log
    metadata, attachments = extras
    scenario = tomllib.loads(attachments["scenario.toml"].data.decode())
    epoch_ns = _epoch_ns(scenario["orbit"]["epoch"])
    assert int(metadata["cfsr"]["epoch_unix_ns"]) == epoch_ns
    assert epoch_ns >= _epoch_ns("2000-01-01T00:00:00+00:00"), "the log starts near 1970"
    for log_time, state in messages["/state"]:
        assert abs(log_time - (epoch_ns + state["t"] * 1e9)) <= 1, (log_time, state["t"])
    for log_time, msg in messages[TF_TOPIC]:
        stamps = {tf["timestamp"]["sec"] * 10**9 + tf["timestamp"]["nsec"] for tf in msg["transforms"]}
        assert stamps == {log_time}
    (t0, scene), *_ = messages["/scene"]
    assert t0 == epoch_ns and all(e["timestamp"]["sec"] * 10**9 + e["timestamp"]["nsec"] == t0 for e in scene["entities"])


def test_metadata_record_and_scenario_attachment(extras):
    metadata, attachments = extras
    meta = metadata["cfsr"]
    version = tomllib.loads((REPO / "Cargo.toml").read_text())["workspace"]["package"]["version"]
    assert meta["cfsr_version"] == version
    words = meta["command_line"].split()
    assert "run" in words and any(w.endswith(os.path.basename(_path())) for w in words), meta["command_line"]
    assert meta["robot_urdf"] == "built-in" and meta["not_attached"] == ""
    scenario = attachments["scenario.toml"]
    assert scenario.media_type == "application/toml"
    default = subprocess.run([_bin(), "scenario"], capture_output=True, text=True, check=True).stdout
    assert tomllib.loads(scenario.data.decode()) == tomllib.loads(default)
    assert meta["scenario_name"] == tomllib.loads(default)["name"]


def test_trail_is_incremental_and_follows_the_end_effector(log):
    _, _, messages = log
    ee = [_pose_in_root(_tree(m), "end_effector")[0] for _, m in messages[TF_TOPIC]]
    markers = messages["/markers"]
    keyframes = messages["/trail"]
    assert len(markers) == len(ee) > 100
    assert 2 <= len(keyframes) <= len(ee) // 16, len(keyframes)
    tol = 2e-6  # micrometre rounding of drawn points

    def close(a, b):
        return max(abs(x - y) for x, y in zip(a, b)) <= tol

    k_frame = -1
    recent_sizes = []
    for k, (log_time, msg) in enumerate(markers):
        recent = [_xyz(p) for p in _entity(msg, "end_effector_trail_recent")["lines"][0]["points"]]
        recent_sizes.append(len(recent))
        first = k - len(recent) + 1
        assert first >= 0 and all(close(p, ee[first + j]) for j, p in enumerate(recent)), f"step {k}"
        while k_frame + 1 < len(keyframes) and keyframes[k_frame + 1][0] <= log_time:
            k_frame += 1
        if k_frame < 0:
            assert first == 0, "points before the first keyframe are all recent"
            continue
        kf = [_xyz(p) for p in _entity(keyframes[k_frame][1], "end_effector_trail")["lines"][0]["points"]]
        assert close(kf[0], ee[0]) and close(kf[-1], recent[0]), f"step {k}: keyframe and recent points do not join"
        # The keyframe is the trail so far in order (decimated): a subsequence of the positions.
        i = 0
        for p in kf:
            while i <= first and not close(p, ee[i]):
                i += 1
            assert i <= first, f"step {k}: keyframe point {p} is not on the trail"
    assert max(recent_sizes) <= 32 and sum(recent_sizes) / len(recent_sizes) < 20, "the recent trail is not bounded"
    grasp = _entity(markers[-1][1], "grasp_point")
    assert grasp["frame_id"] == ROOT and grasp["spheres"]


def _check_arrows(entity, vectors, scales):
    expected = [(v, _norm(v) / s) for v, s in zip(vectors, scales)]
    if any(abs(length - 1e-3) < 1e-5 for _, length in expected):
        return 0  # at the drawing threshold: either way is right
    drawn = [(v, length) for v, length in expected if length >= 1e-3]
    arrows = entity["arrows"]
    assert len(arrows) == len(drawn), (entity["id"], len(arrows), len(drawn))
    for a, (v, length) in zip(arrows, drawn):
        assert abs(a["shaft_length"] + a["head_length"] - length) <= 3e-6, (a, length)
        o = a["pose"]["orientation"]
        direction = _rotate((o["x"], o["y"], o["z"], o["w"]), (1.0, 0.0, 0.0))
        assert max(abs(d - x / _norm(v)) for d, x in zip(direction, v)) < 1e-9, (direction, v)
        assert _xyz(a["pose"]["position"]) == (0.0, 0.0, 0.0)
    return len(arrows)


def test_wrench_arrows_match_the_wrench_topic(log, extras):
    _, _, messages = log
    meta = extras[0]["cfsr"]
    scales = (float(meta["arrow_force_n_per_m"]), float(meta["arrow_torque_nm_per_m"]))
    arrows, wrench = messages["/arrows"], messages["/wrench"]
    assert [t for t, _ in arrows] == [t for t, _ in wrench]
    first_tf = messages[TF_TOPIC][0][1]["transforms"]
    (base,) = [tf["child_frame_id"] for tf in first_tf if tf["parent_frame_id"] == ROOT and tf["child_frame_id"] != "target"]
    drawn = Counter()
    for (_, a), (_, w) in zip(arrows, wrench):
        for entity_id, force, torque in [
            ("base_wrench", "base_force_b", "base_torque_b"),
            ("arm_reaction", "arm_reaction_force_b", "arm_reaction_torque_b"),
        ]:
            e = _entity(a, entity_id)
            assert e["frame_id"] == base and e["frame_locked"]
            drawn[entity_id] += _check_arrows(e, (w[force], w[torque]), scales)
    assert drawn["base_wrench"] > 0 and drawn["arm_reaction"] > 0, drawn


def _layout_topics(node):
    """Topic names a layout panel config refers to (`/topic` keys and `/topic.field` paths)."""
    if isinstance(node, dict):
        for k, v in node.items():
            if k.startswith("/"):
                yield k
            yield from _layout_topics(v)
    elif isinstance(node, list):
        for v in node:
            yield from _layout_topics(v)
    elif isinstance(node, str) and node.startswith("/"):
        yield node.split(".")[0].split("{")[0]


def _mosaic_leaves(node):
    if isinstance(node, str):
        yield node
    elif isinstance(node, dict):
        yield from _mosaic_leaves(node["first"])
        yield from _mosaic_leaves(node["second"])


def test_shipped_layout_opens_this_log(log):
    _, channels, _ = log
    layout = json.loads(LAYOUT.read_text())
    configs = layout["configById"]
    assert set(_mosaic_leaves(layout["layout"])) == set(configs), "every panel placed once"
    assert {"3D", "Plot", "RawMessages"} <= {k.split("!")[0] for k in configs}
    topics = set(_layout_topics(configs))
    assert {"/scene", "/markers", "/trail", "/arrows", "/state", "/wrench", "/errors"} <= topics
    assert topics <= set(channels), f"the layout names topics the log lacks: {sorted(topics - set(channels))}"
    (three_d,) = [v for k, v in configs.items() if k.startswith("3D!")]
    assert three_d["followTf"] == ROOT


def _cmeel_prefix():
    for entry in map(Path, sys.path):
        prefix = entry / "cmeel.prefix"
        if (prefix / "share" / "example-robot-data" / "robots").is_dir():
            return prefix
    pytest.fail("example-robot-data (tests/requirements.txt) is not installed in this Python")


def test_mesh_urdf_logs_model_primitives(tmp_path):
    import xml.etree.ElementTree as ET

    urdf = REPO / "tests" / "fixtures" / "urdf" / "ur5_robot.urdf"
    prefix = _cmeel_prefix()
    scenario = tmp_path / "ur5.toml"
    scenario.write_text(
        f"""name = "UR5 with Collada visuals"
[robot]
urdf = "{urdf}"
[orbit]
epoch = "2031-03-04T05:06:07.25+02:00"
[arm]
task = "joints"
initial_joints = [0.0, -1.0, 1.0, 0.0, 0.5, 0.0]
joint_targets = [0.2, -0.8, 1.2, 0.1, 0.4, 0.0]
reach_start = 0.0
reach_end = 1.0
[simulation]
duration = 1.0
dt = 0.02
log_every = 5
"""
    )
    out = tmp_path / "ur5.mcap"
    env = dict(os.environ, CFSR_PACKAGE_PATH=str(prefix))
    cmd = [_bin(), "run", "--quiet", "--allow-outside-paths", str(scenario), "--mcap", str(out)]
    run = subprocess.run(cmd, capture_output=True, text=True, env=env)
    assert run.returncode == 0, run.stderr
    summary, messages, metadata, attachments = _read(out)
    assert messages[TF_TOPIC][0][0] == _epoch_ns("2031-03-04T03:06:07.25+00:00")
    visuals = [m.get("filename") for m in ET.parse(urdf).getroot().findall("./link/visual/geometry/mesh")]
    assert visuals and all(v.endswith(".dae") for v in visuals)
    (_, scene), = messages["/scene"]
    models = [m for e in scene["entities"] for m in e["models"]]
    assert len(models) == len(visuals), (len(models), len(visuals))
    for m in models:
        assert m["media_type"] == "model/stl" and m["url"] == ""
        stl = base64.b64decode(m["data"])
        (n,) = struct.unpack_from("<I", stl, 80)
        assert n > 100 and len(stl) == 84 + 50 * n, (n, len(stl))
        corners = [struct.unpack_from("<3f", stl, 84 + 50 * k + 12 + 12 * c) for k in range(n) for c in range(3)]
        extent = max(max(p[i] for p in corners) - min(p[i] for p in corners) for i in range(3))
        assert all(math.isfinite(x) for p in corners for x in p) and 0.05 < extent < 1.0, extent
    assert attachments["urdf/ur5_robot.urdf"].data == urdf.read_bytes()
    for uri in set(visuals):
        file = prefix / "share" / uri.removeprefix("package://")
        assert attachments["mesh/" + uri].data == file.read_bytes(), uri
        assert attachments["mesh/" + uri].media_type == "model/vnd.collada+xml"
    assert metadata["cfsr"]["robot_urdf"] == str(urdf) and metadata["cfsr"]["not_attached"] == ""
    assert {c.compression for c in summary.chunk_indexes} == {"zstd"}
