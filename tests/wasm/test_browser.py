"""The browser page (web/), served by ``python3 -m http.server`` exactly as scripts/web.sh
serves it, in Debian's headless Chromium driven over the DevTools protocol (tests/wasm/cdp.py).

Needs the built page (``scripts/web.sh --build-only`` writes web/pkg). Run:
``python3 -m pytest -q tests/wasm/test_browser.py`` (CHROMIUM overrides the browser binary).
Every test opens a fresh page; the canvas at the end of each test is saved as <test>.png in
$CFSR_BROWSER_ARTIFACTS (default: a new temporary directory)."""

import json
import math
import os
import re
import shutil
import socket
import subprocess
import sys
import sysconfig
import tempfile
import time
import tomllib
from contextlib import contextmanager
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from cdp import Browser, Page, decode_png  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WEB = ROOT / "web"
UR5 = ROOT / "tests" / "fixtures" / "urdf" / "ur5_robot.urdf"
# cfsr_core::orbit::constants (WGS-84 / EGM-96 values, m³/s² and m).
EARTH_MU = 3.986004418e14
EARTH_RADIUS = 6378137.0
# render.js BACKGROUND, in 8-bit sRGB.
BACKGROUND = tuple(round(c * 255) for c in (0.035, 0.045, 0.085))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextmanager
def http_server(directory):
    """``python3 -m http.server`` on `directory`, as scripts/web.sh serves web/; yields its URL."""
    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "http.server", str(port), "--bind", "127.0.0.1", "--directory", str(directory)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 15
    while True:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            break
        except OSError:
            if time.monotonic() > deadline:
                proc.kill()
                pytest.fail("python3 -m http.server did not start")
            time.sleep(0.1)
    try:
        yield f"http://127.0.0.1:{port}/"
    finally:
        proc.terminate()
        proc.wait()


@pytest.fixture(scope="module")
def server():
    if not (WEB / "pkg" / "cfsr_wasm_bg.wasm").is_file():
        pytest.fail("web/pkg is missing: build it with scripts/web.sh --build-only")
    with http_server(WEB) as url:
        yield url


@pytest.fixture(scope="module")
def browser():
    chromium = os.environ.get("CHROMIUM") or shutil.which("chromium")
    if not chromium:
        pytest.fail("Debian's chromium is not installed (apt-get install chromium)")
    with tempfile.TemporaryDirectory(prefix="cfsr-chromium-") as profile:
        b = Browser(chromium, profile)
        yield b
        b.close()


@pytest.fixture(scope="module")
def artifacts():
    path = Path(os.environ.get("CFSR_BROWSER_ARTIFACTS") or tempfile.mkdtemp(prefix="cfsr-browser-"))
    path.mkdir(parents=True, exist_ok=True)
    return path


@pytest.fixture
def page(browser, server, request, artifacts):
    p = Page(browser)
    p.call("Page.navigate", {"url": server})
    p.wait_for("window.cfsrPage && window.cfsrPage.snapshot().ready", timeout=30, what="the page to start")
    yield p
    # The last view of every test, for whoever reads a failure.
    (artifacts / f"{request.node.name}.png").write_bytes(p.screenshot(canvas_clip(p, scale=1)))
    errors = p.exceptions()
    p.close()
    assert not errors, f"the page reported errors: {errors}"


def snapshot(page):
    return page.evaluate("window.cfsrPage.snapshot()")


def click(page, element_id):
    page.evaluate(f"document.getElementById({json.dumps(element_id)}).click()")


def run_until(page, t, timeout=30):
    """Lets the page simulate until its clock passes ``t`` (s)."""
    page.wait_for(f"window.cfsrPage.snapshot().t >= {t}", timeout=timeout, what=f"simulated t >= {t} s")


def pause(page):
    if snapshot(page)["running"]:
        click(page, "play")
    assert not snapshot(page)["running"]


def canvas_clip(page, scale=0.5):
    r = page.evaluate("(() => { const r = document.getElementById('scene').getBoundingClientRect(); "
                      "return {x: r.x, y: r.y, width: r.width, height: r.height}; })()")
    return {**r, "scale": scale}


def canvas_pixels(page):
    """(width, height, channels, bytes) of a screenshot of the 3-D canvas, after two frames."""
    frames = snapshot(page)["frames"]
    page.wait_for(f"window.cfsrPage.snapshot().frames >= {frames + 2}", what="two more animation frames")
    return decode_png(page.screenshot(canvas_clip(page)))


def differs(a, b, threshold=12):
    return any(abs(x - y) > threshold for x, y in zip(a, b))


# ---- the tests -----------------------------------------------------------------------------


def scenario(page):
    """The built-in scenario the page flies (TOML from the wasm module)."""
    return tomllib.loads(page.evaluate("window.cfsrPage.scenario()"))


def select_mode(page, mode):
    page.evaluate(f"""(() => {{ const s = document.getElementById('mode'); s.value = {json.dumps(mode)};
        s.dispatchEvent(new Event('change')); }})()""")


def test_page_loads_the_default_scenario(page):
    s = snapshot(page)
    assert s["robot"] == "cfsr_default_servicer"
    assert s["nq"] == 14
    assert s["renderer"], "the WebGL2 renderer did not start (see the page message)"
    assert s["message"] is None, s["message"]
    assert s["mode"] == "controlled_floating"
    # The initial state is the start of the scenario's approach, 9 m behind the target.
    assert s["q0"][:3] == pytest.approx(scenario(page)["base"]["start_position"], abs=1e-12)
    title = page.evaluate("document.title")
    assert "cfsr" in title


def test_simulation_advances(page):
    first = snapshot(page)
    run_until(page, first["t"] + 1.0)
    later = snapshot(page)
    assert later["steps"] >= first["steps"] + 50, (first["steps"], later["steps"])
    assert later["t"] == pytest.approx(later["steps"] * later["dt"], abs=1e-9)
    assert later["q"] != first["q"], "the state did not change"
    # Pause stops the clock; play resumes it.
    pause(page)
    stopped = snapshot(page)["t"]
    time.sleep(0.5)
    assert snapshot(page)["t"] == stopped
    click(page, "play")
    run_until(page, stopped + 0.3)


def fly(page, mode, until):
    """Selects ``mode`` in the page's selector, restarts the scenario, flies it past ``until``
    (s) at 20x and returns the paused page's snapshot."""
    pause(page)
    select_mode(page, mode)
    click(page, "reset")
    page.evaluate("(() => { const s = document.getElementById('time-scale'); s.value = s.max; s.dispatchEvent(new Event('input')); })()")
    assert snapshot(page)["t"] == 0
    click(page, "play")
    run_until(page, until, timeout=60)
    pause(page)
    s = snapshot(page)
    assert s["mode"] == mode
    return s


def test_mode_switch_changes_the_motion(page):
    """The three operation modes fly the first 20 s of the scenario differently, each as its
    closed form says: controlled-floating follows the minimum-jerk approach, free-flying holds
    the base, free-floating (thrusters off) lets the system's centre of mass coast on the
    Clohessy-Wiltshire solution from rest."""
    base = scenario(page)["base"]
    p0, p1 = base["start_position"], base["end_position"]
    t0, t1 = base["start_time"], base["end_time"]

    controlled = fly(page, "controlled_floating", 20.0)
    tau = (controlled["t"] - t0) / (t1 - t0)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    reference = [a + (b - a) * s for a, b in zip(p0, p1)]
    moved = math.dist(controlled["q"][:3], p0)
    assert moved > 0.25, f"the base approached by only {moved} m"
    assert math.dist(controlled["q"][:3], reference) < 1e-6, (controlled["q"][:3], reference)

    flying = fly(page, "free_flying", 20.0)
    assert math.dist(flying["q"][:3], p0) < 1e-4
    assert max(abs(a - b) for a, b in zip(flying["q"][3:7], flying["q0"][3:7])) < 1e-5

    floating = fly(page, "free_floating", 20.0)
    n = math.sqrt(EARTH_MU / (EARTH_RADIUS + scenario(page)["orbit"]["altitude"]) ** 3)
    x0, y0, z0 = floating_com0(page)
    t = floating["t"]
    cw = [
        x0 * (4 - 3 * math.cos(n * t)),
        y0 + 6 * x0 * (math.sin(n * t) - n * t),
        z0 * math.cos(n * t),
    ]
    coast = math.dist(floating["com"], [x0, y0, z0])
    assert coast > 1e-4, coast
    assert math.dist(floating["com"], cw) < 1e-4 * coast, (floating["com"], cw)
    print(f"controlled-floating: moved {moved:.4f} m, {math.dist(controlled['q'][:3], reference):.2e} m from the "
          f"minimum-jerk reference; free-flying: {math.dist(flying['q'][:3], p0):.2e} m; free-floating: CoM "
          f"coasted {coast:.3e} m, {math.dist(floating['com'], cw):.2e} m from Clohessy-Wiltshire")
    # And the modes differ: only controlled-floating flew the approach.
    assert math.dist(floating["q"][:3], p0) < moved / 100


def test_mode_switches_live_while_running(page):
    """Selecting free-floating during the approach switches the running controller at the
    next step: the base wrench hands over to zero over the scenario's `mode.handover_time_s`
    (5 s, docs/missions.md#handovers), smaller on the way, and the base coasts on."""
    run_until(page, 2.0)
    before = snapshot(page)
    assert before["mode"] == "controlled_floating" and before["running"]
    largest = lambda tau: max(abs(f) for f in tau[:6])  # noqa: E731
    assert largest(before["tau"]) > 0, "the approach needs thrust"
    select_mode(page, "free_floating")
    run_until(page, before["t"] + 4.0)
    during = snapshot(page)
    assert during["mode"] == "free_floating" and during["running"]
    assert 0 < largest(during["tau"]) < largest(before["tau"]), (before["tau"][:6], during["tau"][:6])
    run_until(page, before["t"] + 5.5)
    after = snapshot(page)
    assert all(f == 0 for f in after["tau"][:6]), after["tau"][:6]
    assert after["v"][:3] != [0, 0, 0], "the base coasts with the velocity it had"


def test_edited_scenario_runs_to_its_summary_and_a_bad_one_shows_the_key(page):
    def fly_text(text):
        page.evaluate(f"document.getElementById('scenario-text').value = {json.dumps(text)}")
        click(page, "scenario-fly")

    fly_text("[simulation]\nduration = -3.0\n")
    message = page.wait_for("window.cfsrPage.snapshot().message", what="an error message")
    assert message["kind"] == "error" and "simulation.duration" in message["text"], message
    assert snapshot(page)["running"], "the previous run keeps going"
    fly_text('name = "short"\n[simulation]\nduration = 2.0\n')
    page.wait_for("window.cfsrPage.snapshot().finished", timeout=30, what="the 2 s scenario to finish")
    s = snapshot(page)
    assert s["t"] == pytest.approx(2.0, abs=1e-9) and not s["running"]
    summary = page.evaluate("document.getElementById('summary').textContent")
    assert "short" in summary and "final end-effector error" in summary, summary
    assert "complete" in s["message"]["text"]


def test_a_step_the_gains_cannot_resolve_is_refused_and_reset_recovers(page):
    """Joint gains far beyond what a 50 ms RK4 step resolves: the edited scenario is refused
    before it runs, the message names the step and the gain, and Reset flies again."""
    page.evaluate("document.getElementById('scenario-text').value = "
                  + json.dumps("[gains]\njoints_wn = 400.0\n[simulation]\ndt = 0.05\nduration = 20.0\n"))
    click(page, "scenario-fly")
    page.wait_for("(m => m && m.kind === 'error')(window.cfsrPage.snapshot().message)", timeout=30,
                  what="the refused-step message")
    s = snapshot(page)
    assert "simulation.dt" in s["message"]["text"] and "gains.joints_wn" in s["message"]["text"], s["message"]
    assert all(math.isfinite(x) for x in s["q"] + s["v"]), "the previous run's state is kept"
    pause(page)  # the previous run keeps going; paused, Reset must land exactly on t = 0
    click(page, "reset")
    assert snapshot(page)["t"] == 0 and snapshot(page)["message"] is None
    click(page, "play")
    run_until(page, 0.2)


def floating_com0(page):
    """The system centre of mass at the start of the scenario (m, LVLH)."""
    return page.evaluate("Array.from(window.cfsrPage.centerOfMass(window.cfsrPage.snapshot().q0))")


def test_screenshot_shows_the_robot(page):
    pause(page)
    w, h, ch, before = canvas_pixels(page)
    pixels = [before[i : i + 3] for i in range(0, len(before), ch)]
    drawn = sum(differs(p, BACKGROUND) for p in pixels)
    assert drawn > 0.02 * w * h, f"only {drawn} of {w * h} canvas pixels differ from the background"
    # The bus is drawn in gold (render.js: 0.86, 0.66, 0.22, Lambert-shaded): pixels of that hue
    # (green 0.55-0.95 of red, little blue) exist; the red axis and orange links are redder.
    gold = sum(p[0] > 50 and 0.55 * p[0] < p[1] < 0.95 * p[0] and p[2] < 0.5 * p[0] for p in pixels)
    assert gold > 0.001 * w * h, f"no bus-coloured pixels ({gold})"
    # Posing the shoulder with its slider (enabled while paused) moves the drawn arm.
    slider = "document.querySelector('#joints input[data-joint=\"1\"]')"
    assert page.evaluate(f"{slider}.disabled === false"), "joint sliders must be enabled while paused"
    page.evaluate(f"(() => {{ const s = {slider}; s.value = 1.2; s.dispatchEvent(new Event('input')); }})()")
    s = snapshot(page)
    assert s["q"][8] == pytest.approx(1.2, abs=5e-3)  # the slider step is 1/1000 of the range
    assert s["v"][7] == 0, "posing a joint stops it"
    _, _, _, after = canvas_pixels(page)
    changed = sum(differs(before[i : i + 3], after[i : i + 3]) for i in range(0, len(before), ch))
    assert changed > 0.002 * w * h, f"posing the arm changed only {changed} pixels"


def test_malformed_urdf_shows_an_error_and_the_page_keeps_running(page):
    drop = """(() => {
        const dt = new DataTransfer();
        dt.items.add(new File(['<robot name="broken"><link name="a"><inertial>'], 'broken.urdf', {type: 'text/xml'}));
        document.dispatchEvent(new DragEvent('drop', {dataTransfer: dt, bubbles: true, cancelable: true}));
    })()"""
    page.evaluate(drop)
    message = page.wait_for("window.cfsrPage.snapshot().message", what="an error message")
    assert message["kind"] == "error"
    assert "broken.urdf" in message["text"] and "URDF" in message["text"], message
    assert page.evaluate("getComputedStyle(document.getElementById('message')).display") != "none"
    s = snapshot(page)
    assert s["robot"] == "cfsr_default_servicer", "the previous robot must stay loaded"
    assert s["running"]
    run_until(page, s["t"] + 0.3)

    # A valid URDF through the file input replaces the robot.
    doc = page.call("DOM.getDocument")
    node = page.call("DOM.querySelector", {"nodeId": doc["root"]["nodeId"], "selector": "#urdf-file"})["nodeId"]
    page.call("DOM.setFileInputFiles", {"files": [str(UR5)], "nodeId": node})
    page.wait_for("window.cfsrPage.snapshot().robot === 'ur5'", what="the ur5 to load")
    s = snapshot(page)
    assert s["nq"] == 13 and s["message"]["kind"] == "info"
    run_until(page, s["t"] + 0.3)


# ---- URDF mesh visuals ---------------------------------------------------------------------

PANDA = ROOT / "tests" / "fixtures" / "urdf" / "panda.urdf"
PANDA_LINK0 = "package://example-robot-data/robots/panda_description/meshes/visual/link0.dae"


@pytest.fixture(scope="module")
def mesh_site(tmp_path_factory):
    """A site as a robot package would be served: the page under /web/, the Panda URDF under
    /urdf/ (with a copy whose link0 mesh does not exist) and the example-robot-data install
    of the venv (tests/requirements.txt) under /share/, so that `package://` URIs resolve
    from the URDF's URL."""
    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    if not (share / "example-robot-data").is_dir():
        pytest.fail(f"example-robot-data is not installed in {share} (tests/requirements.txt)")
    site = tmp_path_factory.mktemp("mesh-site")
    (site / "web").symlink_to(WEB)
    (site / "share").symlink_to(share)
    (site / "urdf").mkdir()
    text = PANDA.read_text()
    (site / "urdf" / "panda.urdf").write_text(text)
    (site / "urdf" / "missing.urdf").write_text(text.replace(PANDA_LINK0, PANDA_LINK0.replace("link0", "nolink")))
    with http_server(site) as url:
        yield url, share / "example-robot-data" / "robots"


def magenta(pixels):
    """Pixels of render.js MESH_COLOR's hue (0.85, 0.4, 0.9, Lambert-shaded): nothing else
    drawn has blue above 0.8 of red with green below 0.65 of it."""
    return sum(p[0] > 40 and p[2] > 0.8 * p[0] and p[1] < 0.65 * p[0] for p in pixels)


def native_triangles(files):
    """Triangle counts of `files` from the native loader (the example native_mesh)."""
    exe = os.environ.get("CFSR_NATIVE_MESH")
    if not exe:
        pytest.fail("set CFSR_NATIVE_MESH to the native_mesh example (tests/wasm/run.sh builds it)")
    out = subprocess.run([exe, "1", "1", "1", *map(str, files)], check=True, capture_output=True, text=True)
    return [json.loads(line)["triangles"] for line in out.stdout.splitlines()]


def test_urdf_mesh_visuals_are_fetched_from_the_urdf_url_and_drawn(page, mesh_site):
    site, robots = mesh_site
    pause(page)
    w, h, ch, data = canvas_pixels(page)
    assert magenta([data[i : i + 3] for i in range(0, len(data), ch)]) == 0, "the default servicer has no meshes"

    page.call("Page.navigate", {"url": f"{site}web/index.html?urdf=../urdf/panda.urdf"})
    page.wait_for("window.cfsrPage && window.cfsrPage.snapshot().meshTriangles.length > 0", timeout=60,
                  what="the Panda's meshes to load")
    s = snapshot(page)
    assert s["robot"] == "panda" and s["missingMeshes"] == [], s
    uris = re.findall(r"<visual>.*?<mesh filename=\"package://example-robot-data/robots/([^\"]+)\"", PANDA.read_text(), re.S)
    assert s["meshTriangles"] == native_triangles(robots / u for u in uris)
    pause(page)
    w, h, ch, data = canvas_pixels(page)
    drawn = magenta([data[i : i + 3] for i in range(0, len(data), ch)])
    # The 1 m arm some 10 m from the camera covers about 0.17 % of the canvas.
    assert drawn > 0.0008 * w * h, f"only {drawn} of {w * h} canvas pixels are mesh-coloured"

    # A mesh that is not on the server: its body keeps its box, the others are drawn, a note.
    page.call("Page.navigate", {"url": f"{site}web/index.html?urdf=../urdf/missing.urdf"})
    page.wait_for("window.cfsrPage && window.cfsrPage.snapshot().missingMeshes.length > 0", timeout=60,
                  what="the missing mesh to be reported")
    s = snapshot(page)
    assert s["missingMeshes"] == [PANDA_LINK0.replace("link0", "nolink")]
    assert len(s["meshTriangles"]) == len(uris) - 1
    assert s["message"]["kind"] == "info" and "nolink.dae" in s["message"]["text"], s["message"]


# ---- the capture of a free target ----------------------------------------------------------


def tan(pixels):
    """Mask of pixels of render.js TARGET_COLOR's hue (0.62, 0.5, 0.42, Lambert-shaded): green
    0.7-0.9 and blue 0.55-0.8 of red; the bus (blue below 0.5 of red), the links (redder) and the
    arm boxes (blue above red) are not."""
    return [p[0] > 30 and 0.7 * p[0] < p[1] < 0.9 * p[0] and 0.55 * p[0] < p[2] < 0.8 * p[0] for p in pixels]


def test_capture_scenario_flies_and_the_free_target_box_moves(page, server):
    page.call("Page.navigate", {"url": f"{server}?scenario=capture-detumble"})
    page.wait_for("window.cfsrPage && window.cfsrPage.snapshot().ready", timeout=30, what="the page to start")
    s = snapshot(page)
    assert s["scenario"] == "capture-detumble" and s["message"] is None, s
    run_until(page, 0.1)
    pause(page)
    w, h, ch, data = canvas_pixels(page)
    before = tan([data[i : i + 3] for i in range(0, len(data), ch)])
    start = snapshot(page)
    assert len(start["targetPosition"]) == 3, "the page reads the free target's pose"
    assert sum(before) > 0.003 * w * h, f"only {sum(before)} target-coloured pixels"
    # The target tumbles at 3 deg/s (docs/capture.md): 15 s later its box is drawn 45 deg turned.
    page.evaluate("""(() => { const s = document.getElementById('time-scale'); s.value = s.max;
        s.dispatchEvent(new Event('input')); })()""")
    click(page, "play")
    run_until(page, 15, timeout=120)
    pause(page)
    s = snapshot(page)
    assert s["capturePhase"] == "approach" and len(s["targetPosition"]) == 3
    # Its attitude about z: 2 atan2(q_z, q_w) advanced by 3 deg/s times the time flown.
    turn = 2 * (math.atan2(s["targetAttitude"][2], s["targetAttitude"][3])
                - math.atan2(start["targetAttitude"][2], start["targetAttitude"][3]))
    assert math.degrees(turn) == pytest.approx(3 * (s["t"] - start["t"]), abs=0.05)
    _, _, _, later = canvas_pixels(page)
    after = tan([later[i : i + 3] for i in range(0, len(later), ch)])
    assert sum(after) > 0.003 * w * h
    # Pixels of the box in either view that changed (silhouette and the shading of its turned faces).
    moved = sum((b or a) and differs(data[ch * i : ch * i + 3], later[ch * i : ch * i + 3])
                for i, (b, a) in enumerate(zip(before, after)))
    assert moved > 0.2 * sum(before), f"only {moved} target pixels changed ({sum(before)} drawn)"
