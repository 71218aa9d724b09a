"""Robot.animate: frames of a configuration sequence (one camera, the end-effector trail
growing) and the animated GIF it writes, decoded by Pillow, on the CPU adapter (lavapipe)."""

import numpy as np
import pytest
from PIL import Image

import cfsr


def is_trail(frame):
    """Trail-coloured (cyan) pixels: red share under 0.13, green share over 0.3, bright enough."""
    rgb = frame[..., :3].astype(float)
    s = rgb.sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (s > 100) & (rgb[..., 0] / s < 0.13) & (rgb[..., 1] / s > 0.3)


def test_frames_move_the_arm_grow_the_trail_and_match_the_gif(tmp_path):
    robot = cfsr.Robot.default()
    qs = []
    for k in range(4):
        q = robot.neutral()
        q[8] = np.radians(20 * k)
        q[10] = np.radians(-25 * k)
        qs.append(q)
    gif = tmp_path / "arm.gif"
    frames = robot.animate(qs, fps=4, width=320, height=240, gif=gif)
    assert frames.shape == (4, 240, 320, 4) and frames.dtype == np.uint8
    # The arm moves between the first and last frame; the trail starts empty and grows.
    assert np.abs(frames[0].astype(int) - frames[3].astype(int)).sum(axis=-1).astype(bool).sum() > 200
    assert is_trail(frames[0]).sum() == 0 and is_trail(frames[3]).sum() > 50
    with Image.open(gif) as img:
        assert img.n_frames == 4 and img.size == (320, 240)
        assert img.info["duration"] == 250  # ms: 25 centiseconds at 4 frames per second
        for k in range(4):
            img.seek(k)
            decoded = np.asarray(img.convert("RGB"), dtype=float)
            # A 256-colour palette per frame: close to the frame, not equal.
            assert np.abs(decoded - frames[k, ..., :3]).mean() < 6.0


def test_bad_sequences_are_value_errors():
    robot = cfsr.Robot.default()
    with pytest.raises(ValueError):
        robot.animate([])
    with pytest.raises(ValueError):
        robot.animate([robot.neutral()], fps=0.0)
    with pytest.raises(ValueError):
        robot.animate([robot.neutral()[:-1]])
