"""REPORT.md: the header tells a changed learner setting from a changed size; Experiment 1 marks partial runs."""

import json

from experiments.report import _exp1, _exp3, write_report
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


def _exp3_results(replan_failed: dict[str, float]) -> dict:
    task = {"task_success": 0.9, "executions": 10, "task_success_replanning": 0.95}
    return {"objects": {"1": {"push_success": {name: (0.8, 0.7, 0.9) for name in replan_failed},
                              "whole_task": {name: task | {"replan_failed": x} for name, x in replan_failed.items()},
                              "tamp_solved": 1.0}}}


def test_the_failed_replan_lines_leave_out_what_was_not_measured():
    lines = _exp3(_exp3_results({"scripted": 0.25, "ORL1k": float("nan")})).splitlines()
    assert "- 1-object tasks: scripted 25.0 %" in lines
    assert not any("nan" in line for line in lines)
    lines = _exp3(_exp3_results({"scripted": float("nan")})).splitlines()
    assert "- none on record (no replanning runs, or records that predate the reasons)" in lines
    assert not any("nan" in line for line in lines)


def _exp1_results(final_epochs: dict[str, int | None]) -> dict:
    """Experiment 1 results with one configuration per name; None: a results.json written before
    `final_epoch` was kept."""
    config = {"chosen_epoch": 50, "at_chosen": (0.8, 0.7, 0.9), "at_epoch_500": None, "final": (0.8, 0.7, 0.9)}
    return {"scripted_push_success": 0.95, "collection_scripted_push_success": 0.9,
            "transitions": {"100": 1000, "1k": 10000},
            "configs": {name: config | ({} if e is None else {"final_epoch": e}) for name, e in final_epochs.items()}}


def test_a_run_evaluated_part_of_the_way_is_marked():
    lines = _exp1(_exp1_results({"IL100": 1250, "IL1k": 2000}), epochs=2000).splitlines()
    row = {line.split(" | ")[0]: line for line in lines if line.startswith("| IL")}
    assert "at 1250" in row["| IL100"] and " at " not in row["| IL1k"]
    note = [line for line in lines if line.startswith("Evaluated only up to")]
    assert len(note) == 1 and "IL100 (epoch 1250)" in note[0] and "IL1k" not in note[0]


def test_finished_runs_and_older_results_carry_no_mark():
    lines = _exp1(_exp1_results({"IL100": 2000, "IL1k": None}), epochs=2000).splitlines()
    assert not any(line.startswith("Evaluated only up to") for line in lines)
    assert not any(" at " in line for line in lines if line.startswith("| IL"))
