"""GIF and MP4 files from the frames of a tiny push rollout decode with the expected frames and timing."""

import imageio_ffmpeg
import jax
import numpy as np
import pytest
from PIL import Image

from mjx_tamp.evaluate.instances import reference_instances
from mjx_tamp.render.errors import RenderError
from mjx_tamp.render.frames import FrameRenderer
from mjx_tamp.render.grid import grid_columns, tile
from mjx_tamp.render.rollout_trace import scripted, trace_rollouts
from mjx_tamp.render.trajectory import frame_steps, frame_stride, replay
from mjx_tamp.render.video import check_out, write_frames

HORIZON = 6
FPS = 5.0


@pytest.fixture(scope="module")
def rollout_frames():
    """Two scripted pushes on MuJoCo C, every 2nd of 7 states, tiled side by side (odd tile size)."""
    instances = reference_instances(2, seed=0, horizon=HORIZON)
    policy, params = scripted(instances)
    trajectories = trace_rollouts(instances, [0, 1], policy, params, jax.random.PRNGKey(0), HORIZON, "mujoco")
    model = instances.scene().model()
    with FrameRenderer(model, "top", 61, 81) as renderer:
        return replay(model, trajectories, renderer, stride=2, progress=False)


def test_frame_schedule():
    assert frame_stride(0.05, fps=10, speed=1) == 2
    assert frame_stride(0.05, fps=20, speed=2) == 2
    assert frame_stride(0.05, fps=60) == 1
    assert frame_steps(7, 2) == [0, 2, 4, 6]
    assert frame_steps(8, 3) == [0, 3, 6, 7], "the last state is always shown"


def test_grid_tiles_row_by_row():
    images = [np.full((2, 3, 3), k, np.uint8) for k in range(1, 4)]
    assert grid_columns(3) == 2 and grid_columns(4) == 2 and grid_columns(5) == 3
    grid = tile(images, columns=2, gap_px=1)
    assert grid.shape == (5, 7, 3)
    assert grid[0, 0, 0] == 1 and grid[0, 4, 0] == 2 and grid[3, 0, 0] == 3
    assert grid[3, 4, 0] == 255, "an empty cell is background"


def test_rollout_frames_show_motion(rollout_frames):
    assert len(rollout_frames) == 4
    assert rollout_frames[0].shape == (61, 2 * 81 + 4, 3)
    assert not np.array_equal(rollout_frames[0], rollout_frames[-1]), "the arm moves"


@pytest.mark.filterwarnings("ignore:os.fork")  # JAX warns when ffmpeg is started; exec follows at once
def test_mp4_decodes_with_every_frame(tmp_path, rollout_frames):
    path = write_frames(rollout_frames, tmp_path / "push.mp4", FPS)
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    frames = list(reader)
    assert len(frames) == len(rollout_frames)
    assert meta["size"] == (166, 62), "odd sizes are padded to even ones (H.264)"
    assert meta["fps"] == FPS
    decoded = np.frombuffer(frames[-1], np.uint8).reshape(62, 166, 3)[:61]
    assert np.abs(decoded.astype(int) - rollout_frames[-1]).mean() < 12, "lossy, but the same picture"


def test_gif_decodes_with_the_expected_length(tmp_path, rollout_frames):
    path = write_frames(rollout_frames, tmp_path / "push.gif", FPS)
    gif = Image.open(path)
    assert gif.size == (166, 61)
    durations = []
    for k in range(gif.n_frames):  # Pillow merges identical consecutive frames, adding up their delays
        gif.seek(k)
        durations.append(gif.info["duration"])
    assert 2 <= gif.n_frames <= len(rollout_frames)
    assert sum(durations) == len(rollout_frames) * 1000 / FPS


def test_png_is_the_last_frame(tmp_path, rollout_frames):
    path = write_frames(rollout_frames, tmp_path / "last.png", FPS)
    assert np.array_equal(np.asarray(Image.open(path).convert("RGB")), rollout_frames[-1])


def test_unknown_suffix_is_refused():
    with pytest.raises(RenderError, match=r"\.gif, \.mp4"):
        check_out("clip.avi")
