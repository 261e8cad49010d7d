"""Whole-task rates of Experiment 3, from per-problem records (experiments/whole_task.py)."""

import math

from experiments.exp3 import _whole_task_rates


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
    rates = _whole_task_rates(records, ["scripted", "ORL1k"])
    assert rates["scripted"]["executions"] == 2 and rates["ORL1k"]["executions"] == 4
    assert rates["scripted"]["task_success"] == 0.5 and rates["scripted"]["replan_failed"] == 0.5
    assert rates["ORL1k"]["task_success"] == 0.5 and rates["ORL1k"]["task_success_replanning"] == 0.75
    assert rates["ORL1k"]["replan_failed"] == 0.25


def test_records_without_the_reason_give_no_failed_replan_fraction():
    records = [{"solved": True, "skills": {"scripted": _run(True, True, None)}}]
    assert math.isnan(_whole_task_rates(records, ["scripted"])["scripted"]["replan_failed"])
