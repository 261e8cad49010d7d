"""The evaluation noise benchmark (experiments/bench_eval_noise.py) on the instances with known outcomes."""

import jax
import numpy as np
import pytest

from experiments.bench_eval_noise import main, noise, offset_blocks
from mjx_tamp.errors import MjxTampError
from mjx_tamp.evaluate.policies import scripted_policy
from mjx_tamp.evaluate.rollout import scripted_params
from tests.evaluate.conftest import HORIZON


def test_offsets_move_only_the_pushed_blocks_start_in_x_and_y(known_instances):
    moved = offset_blocks(known_instances, 0.001, seed=3)
    changed = np.nonzero(np.any(moved.qpos != known_instances.qpos, axis=0))[0]
    assert len(changed) == 2 and changed[1] == changed[0] + 1, "x and y of one free joint"
    shift = moved.qpos[:, changed] - known_instances.qpos[:, changed]
    assert 0 < np.abs(shift).max() < 0.006
    np.testing.assert_array_equal(offset_blocks(known_instances, 0.0, seed=3).qpos, known_instances.qpos)


@pytest.mark.parametrize("args, message", [
    (["--run", "RUN"], "--run and --epoch together"),
    (["--solver-iterations", "0"], "--solver-iterations must be >= 1"),
    (["--chunks", "0"], "--chunks"),
])
def test_bad_arguments_are_clear_errors(tmp_path, instance_file, args, message):
    with pytest.raises(MjxTampError, match=message):
        main(["--instances", str(instance_file), "--out", str(tmp_path / "n.json"), *args])
    assert not (tmp_path / "n.json").exists()


@pytest.mark.slow
def test_variants_that_change_nothing_change_no_verdict(known_instances):
    result = noise(scripted_policy(), scripted_params(known_instances), known_instances, jax.random.PRNGKey(0), HORIZON,
                   chunks=[2], offsets=1, offset_m=0.0)
    assert result["reference_success_rate"] == 0.5, "the near goal is reached, the far one is not"
    by_name = {r["variant"]: r for r in result["variants"]}
    assert set(by_name) == {"mujoco", "mujoco_offset", "mjx"}
    assert by_name["mujoco_offset"]["changed_verdicts"] == 0, "a zero offset is the reference itself"
    assert by_name["mjx"]["changed_verdicts"] == 0, "the backends agree on these two (test_backends.py)"
    assert by_name["mjx"]["episodes"] == 2 and by_name["mjx"]["success_rate_per_seed"] == [0.5]
    assert result["summary"]["mjx"] == {"mean": 0.5, "min": 0.5, "max": 0.5, "variants": 1}
