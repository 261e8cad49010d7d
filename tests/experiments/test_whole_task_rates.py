"""Whole-task rates from per-problem records (experiments/whole_task.py)."""

import json
import math

import pytest

from experiments.whole_task import main, summarize, task_rates
from mjx_tamp.errors import MjxTampError


def _run(task: bool, replanned_task: bool, replan_error: str | None) -> dict:
    replanning = {"task_success": replanned_task, "push_success": replanned_task, "replans": 1}
    if replan_error is not None:
        replanning["replan_error"] = replan_error
    return {"task_success": task, "push_success": task, "replanning": replanning}


def test_rates_pool_a_policys_seeds_and_count_failed_replans():
    records = [
        {"solved": True, "skills": {"scripted": _run(True, True, ""),
                                    "ORL1k/seed0": _run(False, True, ""),
                                    "ORL1k/seed1": _run(False, False, "b0 is not resting flat on the table")}},
        {"solved": True, "skills": {"scripted": _run(False, False, "no plan from the observed state: budget"),
                                    "ORL1k/seed0": _run(True, True, ""), "ORL1k/seed1": _run(True, True, "")}},
        {"solved": False, "skills": {}},
    ]
    rates = task_rates(records, ["scripted", "ORL1k"])
    assert rates["scripted"]["executions"] == 2 and rates["ORL1k"]["executions"] == 4
    assert rates["scripted"]["task_success"] == 0.5 and rates["scripted"]["replan_failed"] == 0.5
    assert rates["ORL1k"]["task_success"] == 0.5 and rates["ORL1k"]["task_success_replanning"] == 0.75
    assert rates["ORL1k"]["replan_failed"] == 0.25


def test_records_without_the_reason_give_no_failed_replan_fraction():
    records = [{"solved": True, "skills": {"scripted": _run(True, True, None)}}]
    assert math.isnan(task_rates(records, ["scripted"])["scripted"]["replan_failed"])


def test_summary_of_a_file_gives_each_seed_and_the_median_over_seeds(tmp_path, capsys):
    seeds = [(True, True), (False, True), (False, False)]  # (open loop, replanning) of seeds 0, 1, 2
    lines = [{"problem": 0, "solved": True,
              "skills": {"scripted": _run(True, True, ""),
                         **{f"orl1k_seed{i}": _run(*outcome, "") for i, outcome in enumerate(seeds)}}},
             {"problem": 1, "solved": False, "skills": {}}]
    path = tmp_path / "whole_task_1obj.jsonl"
    path.write_text("".join(json.dumps(line) + "\n" for line in lines) + '{"problem": 2, "sol')  # a line cut by a kill
    summary = summarize(path, resamples=50)
    assert (summary["problems"], summary["solved"]) == (2, 1)
    assert summary["skills"]["orl1k_seed1"]["task_success"] == 0.0
    assert summary["skills"]["orl1k_seed1"]["task_success_replanning"] == 1.0
    assert set(summary["median_over_seeds"]) == {"orl1k"}
    median, low, high = summary["median_over_seeds"]["orl1k"]["task_success_replanning"]
    assert median == 1.0 and 0.0 <= low <= high <= 1.0
    main([str(path), "--resamples", "50"])
    assert json.loads(capsys.readouterr().out)[str(path)]["skills"]["scripted"]["task_success"] == 1.0


def test_summary_of_a_missing_or_empty_file_says_what_to_give(tmp_path):
    (tmp_path / "empty.jsonl").write_text("")
    for name in ("missing.jsonl", "empty.jsonl"):
        with pytest.raises(MjxTampError, match="holds no whole-task records"):
            summarize(tmp_path / name)
