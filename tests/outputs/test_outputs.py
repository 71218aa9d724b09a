"""What `cfsr run` and `cfsr compare-modes` write besides the log, read back independently:
the --series table (pyarrow; CSV with the csv module) against the MCAP /state topic, the
--plot and compare-modes figures (parsed SVG: panels, series, log axes covering the data,
legends clear of the plot areas, decimation), the --gif animation (Pillow), the --json table,
the plain progress lines when stderr is a file, and URDF meshes in Collada (.dae) rendered
where the model-derived shapes would leave background (docs/cli.md#run-outputs,
docs/rendering.md#meshes).

CFSR_BIN: the cfsr program (default target/release/cfsr)."""

import csv
import json
import math
import os
import re
import subprocess
import sysconfig
import xml.etree.ElementTree as ET
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from mcap.reader import make_reader
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
CFSR = os.environ.get("CFSR_BIN", str(ROOT / "target" / "release" / "cfsr"))
SVG = "{http://www.w3.org/2000/svg}"
DURATION_S = 20.0


def cfsr(*args, cwd, env=None, check=True):
    """Runs cfsr; stdout and stderr as text."""
    out = subprocess.run([CFSR, *map(str, args)], cwd=cwd, capture_output=True, text=True, env=env, timeout=600)
    if check:
        assert out.returncode == 0, out.stderr
    return out


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A 20 s default scenario run with every output, stderr redirected to a file."""
    d = tmp_path_factory.mktemp("run")
    text = subprocess.run([CFSR, "scenario"], capture_output=True, text=True, check=True).stdout
    text, n = re.subn(r"(?m)^duration = .*$", f"duration = {DURATION_S}", text)
    assert n == 1
    (d / "s.toml").write_text(text)
    with open(d / "stderr.txt", "w") as err:
        out = subprocess.run(
            [CFSR, "run", "s.toml", "--mcap", "r.mcap", "--plot", "r.svg", "--series", "r.parquet",
             "--gif", "r.gif", "--fps", "1"],
            cwd=d, stdout=subprocess.PIPE, stderr=err, text=True, timeout=600,
        )
    assert out.returncode == 0, (d / "stderr.txt").read_text()
    cfsr("run", "s.toml", "--quiet", "--mcap", "r2.mcap", "--series", "r.csv", cwd=d)
    return d


def state_messages(path):
    """The /state messages of an MCAP log: (log time ns, decoded JSON)."""
    with open(path, "rb") as f:
        return [(m.log_time, json.loads(m.data)) for _s, c, m in make_reader(f).iter_messages(topics=["/state"])]


def test_series_parquet_matches_the_mcap_state_topic(run_dir):
    table = pq.read_table(run_dir / "r.parquet").to_pydict()
    states = state_messages(run_dir / "r.mcap")
    assert len(table["t_s"]) == len(states) > 10
    names = list(table)
    q_cols = [c for c in names if c.startswith("base_r_T_") or c.startswith("base_q_TB_")
              or (c.startswith("joint_") and c.endswith("_rad") and "_rate_" not in c)]
    v_cols = [c for c in names if c.startswith("base_v_B_") or c.startswith("base_w_B_") or c.endswith("_rate_radps")]
    assert len(q_cols) == 14 and len(v_cols) == 13, (q_cols, v_cols)
    for i, (_, s) in enumerate(states):
        assert table["t_s"][i] == pytest.approx(s["t"], abs=1e-12)
        assert table["mode"][i] == s["mode"]
        assert [table[c][i] for c in q_cols] == pytest.approx(s["q"], abs=1e-12)
        assert [table[c][i] for c in v_cols] == pytest.approx(s["v"], abs=1e-12)
    # Every column carries a unit or is dimensionless by name (quaternions, cos/sin, mode, flags).
    unitless = re.compile(r"(_q_[A-Z]+_[xyzw]$|_cos$|_sin$|^mode$|^saturated$)")
    units = ("_s", "_m", "_rad", "_mps", "_radps", "_N", "_Nm", "_rad_or_m")
    assert all(c.endswith(units) or unitless.search(c) for c in names), names
    # The end-effector distance is the norm of the two logged positions.
    for i in range(0, len(states), 37):
        d = math.dist([table[f"ee_r_T_{a}_m"][i] for a in "xyz"], [table[f"grasp_r_T_{a}_m"][i] for a in "xyz"])
        assert table["ee_to_grasp_m"][i] == pytest.approx(d, rel=1e-12)


def test_series_csv_holds_the_same_numbers(run_dir):
    table = pq.read_table(run_dir / "r.parquet").to_pydict()
    with open(run_dir / "r.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == list(table)
    assert len(rows) == len(table["t_s"])
    for i in (0, len(rows) // 2, len(rows) - 1):
        for c in ("t_s", "base_r_T_y_m", "base_force_B_x_N", "ee_to_grasp_m"):
            assert float(rows[i][c]) == table[c][i]


def panels(svg_path):
    """Each panel of a figure: title, y-axis attributes, plot-area rect, legend boxes, series points."""
    root = ET.parse(svg_path).getroot()
    out = []
    for g in root.iter(f"{SVG}g"):
        if g.get("class") != "panel":
            continue
        yaxis = next(a for a in g.iter(f"{SVG}g") if a.get("class") == "y-axis")
        area = next(r for r in g.iter(f"{SVG}rect") if r.get("class") == "plot-area")
        legend = next((a for a in g.iter(f"{SVG}g") if a.get("class") == "legend"), None)
        series = {}
        for p in g.iter(f"{SVG}polyline"):
            pts = [tuple(map(float, xy.split(","))) for xy in p.get("points").split()]
            series.setdefault(p.get("data-series"), []).append(pts)
        out.append({
            "title": g.get("data-title"),
            "scale": yaxis.get("data-scale"),
            "y": (float(yaxis.get("data-min")), float(yaxis.get("data-max"))),
            "area": tuple(float(area.get(k)) for k in ("x", "y", "width", "height")),
            "legend_y": [float(t.get("y")) for t in legend.iter(f"{SVG}text")] if legend is not None else [],
            "series": series,
        })
    return out


def check_layout(p):
    """Legend rows above the plot area; every point inside it (x) and the curves kept short."""
    x, y, w, h = p["area"]
    assert p["legend_y"] and all(ly < y for ly in p["legend_y"]), p["title"]
    for runs in p["series"].values():
        for pts in runs:
            assert len(pts) <= 1200
            assert all(x - 0.01 <= px <= x + w + 0.01 for px, _ in pts)


def test_run_plot_has_the_panels_series_and_a_log_error_axis(run_dir):
    figure = panels(run_dir / "r.svg")
    titles = [p["title"] for p in figure]
    assert titles[0].startswith("base position in LVLH") and len(titles) == 6, titles
    by = {p["title"].split(" (")[0]: p for p in figure}
    assert set(by["base position in LVLH"]["series"]) == {"x", "y", "z"}
    assert "rotation from start" in by["base attitude"]["series"]
    assert {"|F|", "limit"} <= set(by["base force"]["series"])
    assert {"|n|", "limit"} <= set(by["base torque"]["series"])
    joints = by["joint torques"]["series"]
    assert sum(not k.startswith("limit") for k in joints) == 7 and any(k.startswith("limit ±") for k in joints)
    ee = by["end effector to grasp point"]
    assert ee["scale"] == "log"
    dist = pq.read_table(run_dir / "r.parquet").column("ee_to_grasp_m").to_pylist()
    lo, hi = ee["y"]
    assert lo <= min(dist) and hi >= max(dist) and hi / lo >= 10, (lo, hi, min(dist), max(dist))
    # The force limit line sits at the scenario's 20 N: on the axis, above the data.
    f = by["base force"]
    assert f["y"][1] >= 20.0
    for p in figure:
        check_layout(p)


def test_gif_has_one_frame_per_simulated_second(run_dir):
    with Image.open(run_dir / "r.gif") as gif:
        assert gif.format == "GIF" and gif.size == (480, 360)
        assert gif.n_frames == int(DURATION_S) + 1
        assert gif.info["duration"] == 1000  # ms: 100 centiseconds at 1 frame per second


def test_progress_is_a_few_plain_lines_when_stderr_is_a_file(run_dir):
    err = (run_dir / "stderr.txt").read_text()
    assert "\r" not in err
    lines = [l for l in err.splitlines() if l.startswith("cfsr: ")]
    percents = [int(l.split()[1].rstrip("%")) for l in lines]
    # Every quarter once, in order (a slow machine adds a line per 10 s of wall-clock time).
    assert {0, 25, 50, 75, 100} <= set(percents) and percents == sorted(percents), err
    assert len(lines) < 12 and not err.replace("\n", "").startswith("["), err


def test_compare_modes_figure_and_json(run_dir):
    cfsr("compare-modes", "s.toml", "--quiet", "--plot", "c.svg", "--json", "c.json", cwd=run_dir)
    doc = json.loads((run_dir / "c.json").read_text())
    modes = [m["mode"] for m in doc["modes"]]
    assert modes == ["controlled_floating", "free_flying", "free_floating"]
    figure = panels(run_dir / "c.svg")
    by = {p["title"]: p for p in figure}
    assert set(by) >= {"end effector to grasp point", "base rotation from start", "base displacement from start"}
    for p in figure:
        assert set(p["series"]) == set(modes), p["title"]
        check_layout(p)
    ee = by["end effector to grasp point"]
    assert ee["scale"] == "log"
    finals = [m["final_ee_error_m"] for m in doc["modes"]]
    assert ee["y"][0] <= min(finals) and ee["y"][1] >= max(finals)
    # Free-floating turns the base; the other two modes hold it: the rotation panel's axis
    # reaches the largest base attitude change of the table (deg).
    rot = by["base rotation from start"]
    assert rot["y"][1] >= max(math.degrees(m["base_attitude_change_rad"]) for m in doc["modes"]) - 1e-9


def test_outputs_equal_to_inputs_are_refused(run_dir):
    out = cfsr("run", "s.toml", "--quiet", "--mcap", "x.mcap", "--series", "s.toml", cwd=run_dir, check=False)
    assert out.returncode != 0 and "refusing to overwrite an input" in out.stderr
    out = cfsr("run", "s.toml", "--quiet", "--mcap", "x.mcap", "--series", "r.txt", cwd=run_dir, check=False)
    assert out.returncode != 0 and "--series" in out.stderr


def robot_pixels(png):
    """Pixels that differ from the background colour (the top-left pixel)."""
    img = Image.open(png).convert("RGB")
    bg = img.getpixel((0, 0))
    return {(x, y) for y in range(img.height) for x in range(img.width)
            if sum(abs(a - b) for a, b in zip(img.getpixel((x, y)), bg)) > 30}


def test_collada_meshes_are_rendered(tmp_path):
    """The Panda's visual meshes are Collada. Drawn, they give the silhouette of its collision
    meshes (STL hulls of the same links, from the same package) and not the shapes derived
    from its model (the URDF without geometry: capsules far wider than the links); no link
    falls back (no note)."""
    # example-robot-data (tests/requirements.txt) installs its robots under cmeel.prefix/share.
    prefix = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
    assert (prefix / "share" / "example-robot-data").is_dir(), prefix
    urdf = ROOT / "tests" / "fixtures" / "urdf" / "panda.urdf"
    env = dict(os.environ, CFSR_PACKAGE_PATH=str(prefix))
    args = ["--no-axes", "--no-com", "--width", "320", "--height", "240", "--view", "radial"]
    meshes = cfsr("render", "--urdf", urdf, "-o", tmp_path / "mesh.png", *args, cwd=tmp_path, env=env)
    assert "note" not in meshes.stderr, meshes.stderr
    text = urdf.read_text()
    variants = {
        "collision": re.sub(r"<visual>.*?</visual>", "", text, flags=re.S),
        "bare": re.sub(r"<visual>.*?</visual>|<collision>.*?</collision>", "", text, flags=re.S),
    }
    px = {"mesh": robot_pixels(tmp_path / "mesh.png")}
    for name, xml in variants.items():
        (tmp_path / f"{name}.urdf").write_text(xml)
        cfsr("render", "--urdf", f"{name}.urdf", "-o", tmp_path / f"{name}.png", *args, cwd=tmp_path, env=env)
        px[name] = robot_pixels(tmp_path / f"{name}.png")

    def iou(a, b):
        return len(a & b) / len(a | b)

    assert len(px["mesh"]) > 2000
    assert iou(px["mesh"], px["collision"]) > 0.8, iou(px["mesh"], px["collision"])
    assert iou(px["mesh"], px["bare"]) < 0.75, iou(px["mesh"], px["bare"])
    # Where the derived capsules would be, the meshes leave background.
    assert len(px["bare"] - px["mesh"]) > 0.25 * len(px["bare"])
