"""`mjx-tamp render`: files and JSON records for scenes, plans and rollouts; errors that say what to do."""

import json
import re

import imageio_ffmpeg
import pytest
from PIL import Image

from mjx_tamp.cli import main
from mjx_tamp.evaluate.instances import reference_instances

SMALL = ["--width", "64", "--height", "48", "--no-progress", "--json"]


def _record(capsys) -> dict:
    return json.loads(capsys.readouterr().out.strip().splitlines()[-1])


def test_scene_png(tmp_path, capsys):
    out = tmp_path / "scene.png"
    assert main(["render", "scene", "--objects", "2", "--out", str(out), "--width", "64", "--height", "48",
                 "--json"]) == 0
    record = _record(capsys)
    assert record["out"] == str(out) and record["frames"] == 1
    assert Image.open(out).size == (64, 48)


def test_plan_gif_has_a_frame_every_fps_of_motion(tmp_path, capsys):
    out = tmp_path / "plan.gif"
    assert main(["render", "plan", "--objects", "1", "--out", str(out), "--fps", "2", *SMALL]) == 0
    record = _record(capsys)
    assert record["solved"] and record["skills"] == ["move_base", "align", "push"]
    steps, stride = record["control_steps"], 10  # 20 Hz control, 2 frames per second of motion
    assert record["frames"] == len(range(0, steps + 1, stride)) + (steps % stride != 0), "and the last state"
    assert Image.open(out).size == (64, 48)


@pytest.mark.filterwarnings("ignore:os.fork")
def test_scripted_rollout_grid_mp4(tmp_path, capsys):
    instances = reference_instances(2, seed=0, horizon=4).save(tmp_path / "instances.npz")
    out = tmp_path / "push.mp4"
    assert main(["render", "rollout", "--scripted", "--instances", str(instances), "--grid", "2", "--horizon", "4",
                 "--backend", "mujoco", "--fps", "20", "--out", str(out), *SMALL]) == 0
    record = _record(capsys)
    assert record["instances"] == [0, 1] and len(record["reached"]) == 2
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    assert len(list(reader)) == record["frames"] == 5
    assert meta["size"] == tuple(record["frame_size"]) == (2 * 64 + 4, 48)


@pytest.mark.parametrize("argv, message", [
    (["render", "plan", "--out", "plan.avi"], "must end in one of"),
    (["render", "plan"], "give --out FILE"),
    (["render", "plan", "--viewer"], "needs a display"),
    (["render", "scene", "--out", "scene.gif"], r"one of \.png"),
    (["render", "rollout", "RUN", "--scripted", "--instances", "x.npz", "--out", "a.gif"], "either a run folder"),
])
def test_bad_requests_exit_2_with_advice(argv, message, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(argv) == 2
    assert re.search(message, capsys.readouterr().err)


def test_run_folder_without_checkpoints(tmp_path, capsys):
    instances = reference_instances(1, seed=0, horizon=4).save(tmp_path / "instances.npz")
    argv = ["render", "rollout", str(tmp_path), "--instances", str(instances), "--out", str(tmp_path / "a.gif")]
    assert main(argv) == 2
    assert "no checkpoints/ folder" in capsys.readouterr().err


def test_learned_rollout_of_one_seed_and_checkpoint(tmp_path, toy_path, capsys):
    from learners import fit
    from tests.learners.tiny import tiny_config

    run = tmp_path / "run"
    fit(tiny_config("bc-rnn", toy_path, seeds=2, epochs=2, checkpoint_every=1), run, progress=False)
    instances = reference_instances(1, seed=0, horizon=3).save(tmp_path / "instances.npz")
    argv = ["render", "rollout", str(run), "--instances", str(instances), "--horizon", "3", "--backend", "mujoco"]
    assert main([*argv, "--epoch", "1", "--seed-index", "1", "--out", str(tmp_path / "end.png"), *SMALL]) == 0
    record = _record(capsys)
    assert (record["policy"], record["epoch"], record["seed_index"], record["frames"]) == ("bc-rnn", 1, 1, 1)
    assert Image.open(tmp_path / "end.png").size == (64, 48)
    assert main([*argv, "--seed-index", "2", "--out", str(tmp_path / "x.gif")]) == 2
    assert "seeds 0..1" in capsys.readouterr().err
