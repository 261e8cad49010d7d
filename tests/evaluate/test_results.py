import numpy as np
import pytest

from mjx_tamp.errors import MjxTampError
from mjx_tamp.evaluate.results import RESULT_FIELDS, Evaluation


def _evaluation(epochs, seeds=2, instances=3, policy="bcq", offset=0.0):
    shape = (len(epochs), seeds, instances)
    base = np.arange(np.prod(shape), dtype=float).reshape(shape) + offset
    return Evaluation(policy, list(epochs), base > 4, base > 6, base, base.astype(int), base < 0)


def test_merged_checkpoints_come_in_epoch_order():
    early, late = _evaluation([50, 150]), _evaluation([100, 200], offset=100.0)
    merged = early.merged(late)
    assert merged.epochs == [50, 100, 150, 200]
    np.testing.assert_array_equal(merged.final_distance_m[[0, 2]], early.final_distance_m)
    np.testing.assert_array_equal(merged.final_distance_m[[1, 3]], late.final_distance_m)
    assert all(getattr(merged, f).shape == (4, 2, 3) for f in RESULT_FIELDS)


def test_the_newer_part_wins_where_both_hold_a_checkpoint():
    merged = _evaluation([50, 100]).merged(_evaluation([100], offset=100.0))
    assert merged.epochs == [50, 100]
    assert merged.final_distance_m[1].min() >= 100.0


def test_evaluations_of_other_policies_or_shapes_are_refused():
    with pytest.raises(MjxTampError, match="cannot merge"):
        _evaluation([50]).merged(_evaluation([100], policy="bc-rnn"))
    with pytest.raises(MjxTampError, match="cannot merge"):
        _evaluation([50]).merged(_evaluation([100], seeds=3))
