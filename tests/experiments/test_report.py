"""REPORT.md's header tells a changed learner setting from a changed size."""

import json

from experiments.report import write_report
from experiments.scales import SCALES, with_overrides


def _header(tmp_path, overrides: dict[str, str]) -> str:
    scale = with_overrides(SCALES["paper"], overrides)
    (tmp_path / "scale.json").write_text(json.dumps(scale.to_json()))
    return write_report(tmp_path).read_text().splitlines()[2]


def test_the_paper_preset_is_reported_as_the_paper_scale(tmp_path):
    header = _header(tmp_path, {})
    assert "Changed" not in header and "not the paper's scale" not in header


def test_a_learner_setting_keeps_the_paper_sizes_and_is_named(tmp_path):
    header = _header(tmp_path, {"learner_overrides": json.dumps({"bcq": {"algo.perturbation_scale": "0"}})})
    assert "perturbation_scale" in header and "The sizes are the paper's" in header
    assert "not the paper's scale" not in header


def test_a_changed_size_is_not_the_paper_scale(tmp_path):
    header = _header(tmp_path, {"seeds": "3"})
    assert "'seeds': 3" in header and "not the paper's scale" in header
