"""Headless frames (OSMesa on CPU, EGL on GPU machines): not blank, cameras differ, goal disks are drawn."""

import mujoco
import numpy as np
import pytest

from mjx_tamp.errors import MjxTampError
from mjx_tamp.render.frames import FrameRenderer, Marker
from mjx_tamp.render.snapshot import render_frame, write_png
from models import SceneConfig, build_scene

H, W = 48, 64


@pytest.fixture(scope="module")
def scene_state():
    scene = build_scene(SceneConfig(n_objects=1, seed=0))
    model = scene.model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("init").id)
    mujoco.mj_forward(model, data)
    return scene, model, data


def test_frame_is_not_blank(scene_state):
    _, model, data = scene_state
    image = render_frame(model, data, height=H, width=W)
    assert image.shape == (H, W, 3) and image.dtype == np.uint8
    assert image.std() > 10, "a blank or uniform frame"
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 20


def test_cameras_and_goal_disk(scene_state):
    scene, model, data = scene_state
    p_world_goal = np.array([*scene.objects[0].p_world_goal[:2], scene.table.top_z])
    with FrameRenderer(model, "top", H, W) as renderer:
        plain = renderer.render(data)
        marked = renderer.render(data, (Marker(p_world_goal, 0.05, (1.0, 0.0, 1.0, 1.0)),))
        assert np.array_equal(renderer.render(data), plain), "markers do not stay in the scene"
    with FrameRenderer(model, "overview", H, W) as renderer:
        overview = renderer.render(data)
    assert not np.array_equal(plain, overview)
    changed = np.any(marked != plain, axis=-1)
    assert 0 < changed.mean() < 0.2, "the disk covers a small part of the frame"
    magenta = (marked[..., 0] > 150) & (marked[..., 1] < 80) & (marked[..., 2] > 150)
    assert magenta.sum() > 3


def test_unknown_camera_says_which_exist(scene_state):
    _, model, _ = scene_state
    with pytest.raises(Exception, match="overview.*top"):
        FrameRenderer(model, "nope", H, W)


def test_no_headless_backend_and_no_display_is_a_clear_error(scene_state, monkeypatch):
    # without it MuJoCo falls back to GLFW windows, which can abort the whole process
    _, model, _ = scene_state
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(Exception, match="libosmesa6"):
        FrameRenderer(model, "overview", H, W)


def test_frame_larger_than_the_default_buffer_and_png(tmp_path, scene_state):
    _, model, data = scene_state
    image = render_frame(model, data, height=500, width=700)
    assert image.shape == (500, 700, 3)
    from PIL import Image

    path = write_png(image[::10, ::10], tmp_path / "f.png")
    assert Image.open(path).size == (70, 50)


def test_rendering_switched_off_is_a_clear_error(scene_state, monkeypatch):
    # MUJOCO_GL=disable: mujoco then has no GLContext at all
    _, model, _ = scene_state
    monkeypatch.setenv("MUJOCO_GL", "disable")
    monkeypatch.delattr(mujoco, "GLContext", raising=False)
    with pytest.raises(MjxTampError, match="MUJOCO_GL='disable'"):
        FrameRenderer(model, "overview", H, W)
