"""Experiment 3 (long horizon): 1, 2 and 3 blocks, one not graspable; the scripted push against the
IL and ORL policies trained on `exp3_demos` demos (the paper's IL1k and ORL1k), at the checkpoint
Experiment 1 chose.

Push-skill success (the paper's Table I): every seed on the k-block evaluation instances (MJX),
median ± 90 % bootstrap CI over seeds; the scripted push is one deterministic policy, so its figure is
its success rate over the instances, with an interval that resamples instances. Whole-task success:
TAMP plans executed end to end with each push skill (experiments/whole_task.py), open loop as in the
paper and, beyond it, solving again after every push that leaves its block off plan. Writes
exp3/table.csv, exp3/table.md and exp3/results.json. A learned policy the workspace may not train is
taken from its finished run, else from its cached evaluations and the whole-task records already
written (a folder brought back without checkpoints); with neither it is left out and listed under
"missing".
"""

from __future__ import annotations

import json

import numpy as np

from experiments.exp1 import chosen_epoch
from experiments.scales import collect_workers
from experiments.stages import Workspace, config_name, per_seed_rates, write_csv
from experiments.stats import mean_ci, median_ci
from experiments.whole_task import RATES, run_problems, task_rates
from mjx_tamp.evaluate.instances import load_instances

LEARNED = ("bc-rnn", "bcq")


def run(ws: Workspace) -> dict:
    s = ws.scale
    out = ws.root / "exp3"
    out.mkdir(exist_ok=True)
    chosen, missing = {}, []
    skills = {"scripted": {"push": "scripted"}}
    for algo in LEARNED:
        name = config_name(algo, s.exp3_demos)
        evaluation = ws.learned(algo, s.exp3_demos, ws.instances(1))
        if evaluation is None:
            missing.append(name)
            continue
        chosen[name] = chosen_epoch(evaluation)
        run_dir = ws.trained(algo, s.exp3_demos)  # None: only its evaluations and whole-task records are here
        if run_dir is not None:
            skills |= {f"{name}/seed{i}": {"push": str(run_dir), "epoch": chosen[name], "seed_index": i}
                       for i in range(min(s.whole_task_seeds, s.seeds))}
    results = {"scale": s.name, "chosen_epochs": chosen, "objects": {}, "missing": missing}
    rows = []
    for k in s.objects:
        instances = ws.instances(k)
        scripted = ws.scripted(instances).success[0, 0].astype(float)
        push = {"scripted": mean_ci(scripted, s.bootstrap)}
        for algo, name in ((a, config_name(a, s.exp3_demos)) for a in LEARNED):
            evaluation = ws.learned(algo, s.exp3_demos, instances, [chosen[name]]) if name in chosen else None
            if evaluation is not None:
                push[name] = median_ci(per_seed_rates(evaluation)[0], s.bootstrap)
            elif name in chosen:
                missing.append(f"{name} on {k} objects")
        records = run_problems(out / f"whole_task_{k}obj.jsonl", k, s.whole_task_problems, s.instance_seed,
                               s.budget_s, skills, collect_workers(), s.whole_task_replans)
        task = task_rates(records, list(push))
        results["objects"][str(k)] = {"push_success": push, "whole_task": task,
                                      "tamp_solved": float(np.mean([r["solved"] for r in records])),
                                      "instances": load_instances(instances).source}
        rows += [(k, name, *push[name], *(task[name][key] for key in RATES)) for name in push]
    header = ("objects", "policy", "push_median", "push_ci90_low", "push_ci90_high", "task_success", "task_push_success",
              "task_success_replanning", "task_push_success_replanning")
    write_csv(out / "table.csv", header, rows)
    (out / "table.md").write_text(table_markdown(rows))
    (out / "results.json").write_text(json.dumps(results, indent=2) + "\n")
    return results


def table_markdown(rows) -> str:
    lines = ["| objects | policy | push success (median over seeds [90% CI]; scripted: rate over instances) "
             "| whole-task success | push success in whole task | whole-task success, replanning "
             "| push success in whole task, replanning |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {k} | {name} | {100 * m:.1f} [{100 * lo:.1f}, {100 * hi:.1f}] | "
              + " | ".join(f"{100 * x:.1f}" for x in rates) + " |"
              for k, name, m, lo, hi, *rates in rows]
    return "\n".join(lines) + "\n"
