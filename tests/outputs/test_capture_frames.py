"""Frames of a capture-detumble run draw the free target at its simulated pose
(docs/capture.md#capture-detumble, docs/rendering.md): the target tumbles at 3 deg/s, so 15 s
apart its box (the target colour of cfsr-viz) is drawn 45 deg turned and most of its pixels
change; in the default scenario, whose prescribed target turns at 0.2 deg/s, the same 15 s
change few of them. The frames are read back with Pillow.

CFSR_BIN: the cfsr program (default target/release/cfsr)."""

import os
import subprocess
from pathlib import Path

from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
CFSR = os.environ.get("CFSR_BIN", str(ROOT / "target" / "release" / "cfsr"))
FPS = 1 / 15


def frames(cwd, *scenario):
    """The first two --frames images (15 s apart) of `cfsr run SCENARIO`, as RGB bytes."""
    out = subprocess.run([CFSR, "run", *scenario, "--quiet", "--mcap", "r.mcap", "--frames", "f", "--fps", str(FPS)],
                         cwd=cwd, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    images = [Image.open(cwd / "f" / f"frame_0000{i}.png").convert("RGB") for i in (0, 1)]
    assert images[0].size == images[1].size
    return images[0].size, [im.tobytes() for im in images]


def target_mask(data):
    """Pixels of cfsr-viz's target colour (0.62, 0.62, 0.66, shaded): red and green within 5 %,
    blue 1.0-1.2 of red; the bus (gold), the arm (blue 1.56 of red) and the markers are not."""
    px = [data[i : i + 3] for i in range(0, len(data), 3)]
    return [p[0] > 25 and abs(p[0] - p[1]) <= 0.05 * p[0] + 2 and p[0] <= p[2] <= 1.2 * p[0] + 3 for p in px]


def target_change(data):
    """(target pixels of the first frame, pixels of the box in either frame that changed)."""
    a, b = data
    ma, mb = target_mask(a), target_mask(b)
    changed = sum((x or y) and max(abs(a[3 * i + k] - b[3 * i + k]) for k in range(3)) > 12
                  for i, (x, y) in enumerate(zip(ma, mb)))
    return sum(ma), sum(mb), changed


def test_capture_frames_draw_the_free_target_at_its_pose(tmp_path):
    (tmp_path / "capture").mkdir()
    (tmp_path / "default").mkdir()
    (w, h), capture = frames(tmp_path / "capture", "--scenario", "capture-detumble")
    drawn0, drawn1, changed = target_change(capture)
    assert drawn0 > 0.02 * w * h and drawn1 > 0.02 * w * h, (drawn0, drawn1, w * h)
    assert changed > 0.3 * drawn0, f"the 45 deg turn changed {changed} of {drawn0} target pixels"
    _, default = frames(tmp_path / "default")
    d0, _, d_changed = target_change(default)
    assert d0 > 0.02 * w * h
    assert d_changed / d0 < 0.5 * changed / drawn0, (d_changed, d0, changed, drawn0)
