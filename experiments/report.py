"""REPORT.md: our numbers beside the paper's (../shared facts §A), from the experiments' results.json."""

from __future__ import annotations

import json
import math
from pathlib import Path

from experiments.scales import SCALES

# The paper's figures (Watanabe et al.; push success in %, median ± 90 % CI over 20 seeds, 100 instances)
PAPER_TABLE_I = {1: {"IL1k": 56.0, "ORL1k": 55.0, "scripted": 24.0},
                 2: {"IL1k": 62.0, "ORL1k": 67.0, "scripted": 23.0},
                 3: {"IL1k": 54.0, "ORL1k": 57.5, "scripted": 18.0}}
PAPER_TRANSITIONS = {"100": 8_333, "1k": 83_342, "10k": 825_770}
PAPER_SCRIPTED = 24.0
# Scale fields that set hyperparameters rather than sizes: changing them keeps the paper's protocol.
SETTINGS = {"learner_overrides", "tqc_overrides"}


def write_report(root: Path) -> Path:
    results = {name: json.loads(p.read_text()) for name in ("exp1", "exp2", "exp3")
               if (p := root / name / "results.json").exists()}
    scale = json.loads((root / "scale.json").read_text())
    preset = json.loads(json.dumps(SCALES[scale["name"]].to_json()))
    changed = {k: v for k, v in scale.items() if preset.get(k) != v}
    resized = scale["name"] != "paper" or set(changed) - SETTINGS
    parts = [f"# mjx_tamp experiments — scale `{scale['name']}`\n",
             f"{scale['seeds']} seeds per offline configuration, {scale['epochs']} epochs, "
             f"{scale['instances']} evaluation instances per object count. Paper: 20 seeds, 2000 epochs, 100 instances."
             + (f" Changed from the `{scale['name']}` preset: {changed}." if changed else "")
             + (" **This is not the paper's scale: the numbers test the pipeline, not the method.**" if resized
                else " The sizes are the paper's; only these learner settings differ from it." if changed else "")
             + "\n"]
    if "exp1" in results:
        parts.append(_exp1(results["exp1"], scale["epochs"]))
    if "exp2" in results:
        parts.append(_exp2(results["exp2"]))
    if "exp3" in results:
        parts.append(_exp3(results["exp3"]))
    path = root / "REPORT.md"
    path.write_text("\n".join(parts))
    return path


def _missing(r: dict) -> str:
    """A line naming the configurations left out of an experiment (not trained in this folder)."""
    names = r.get("missing") or []
    return f"\nNot trained in this folder (left out): {', '.join(names)}.\n" if names else ""


def _pct(x) -> str:
    return f"{100 * x:.1f}"


def _ci(triple) -> str:
    m, lo, hi = triple
    return f"{_pct(m)} [{_pct(lo)}, {_pct(hi)}]"


def _exp1(r: dict, epochs: int) -> str:
    """The table of Experiment 1; `epochs` is the scale's, so that a run evaluated only part of the way
    (its final checkpoint earlier) is marked as such rather than read as finished."""
    base, collected = r["scripted_push_success"], r["collection_scripted_push_success"]
    partial = {name: c["final_epoch"] for name, c in r["configs"].items() if c.get("final_epoch", epochs) < epochs}
    lines = ["## Experiment 1 — dataset size\n",
             f"Scripted push on the evaluation instances: {_pct(base)} % (collection's executor: "
             f"{_pct(collected) if collected is not None else '—'} %; paper: {PAPER_SCRIPTED:.0f} %).\n"
             + _missing(r),
             "| config | transitions (paper) | chosen epoch | success at chosen epoch | at epoch 500 | final | above scripted | ≥ 2× scripted at 500 |",
             "|---|---|---|---|---|---|---|---|"]
    for name, c in r["configs"].items():
        size = name.removeprefix("IL").removeprefix("ORL")
        paper = PAPER_TRANSITIONS.get(size)
        at500 = c["at_epoch_500"]
        lines.append(f"| {name} | {r['transitions'][size]:,} ({f'{paper:,}' if paper else '—'}) | {c['chosen_epoch']} | "
                     f"{_ci(c['at_chosen'])} | {_ci(at500) if at500 else '—'} | {_ci(c['final'])}"
                     f"{f' at {partial[name]}' if name in partial else ''} | "
                     f"{'yes' if c['final'][0] > base else 'no'} | "
                     f"{('yes' if at500[0] >= 2 * base else 'no') if at500 else '—'} |")
    if partial:
        lines += ["", f"Evaluated only up to an earlier checkpoint than epoch {epochs} (so the chosen epoch is the best so "
                  "far, and final is that checkpoint): " + ", ".join(f"{n} (epoch {e})" for n, e in partial.items()) + "."]
    lines += ["", "Figure: `exp1/success_vs_epoch.png`; every number: `exp1/success.csv`, `exp1/summary.csv`.",
              "Paper: all six learned policies above the scripted push; ORL1k and ORL10k at least twice it after "
              "500 epochs. Our scripted push is much stronger than the paper's (see experiments/BENCHMARKS.md: short "
              "pushes toward the nearest region goal, straight-line push paths), which raises the bar.\n"]
    return "\n".join(lines)


def _exp2(r: dict) -> str:
    t = r["tqc"]
    online = (f"TQC + HER ({t['seeds']} seeds): median success {_pct(t['final_median'])} % after "
              f"{t['interactions'][-1]:,} interactions per seed (best checkpoint {_pct(t['best_median'])} %); "
              if t else "TQC + HER: not run; ")
    lines = ["## Experiment 2 — sample efficiency\n",
             online + f"scripted push {_pct(r['scripted_push_success'])} %. Paper: TQC + HER never reached the 24 % "
             "scripted baseline in 1M interactions.\n" + _missing(r),
             "| offline policy | dataset transitions | epoch | median success | IQR |", "|---|---|---|---|---|"]
    lines += [f"| {n} | {o['transitions']:,} | {o['epoch']} | {_pct(o['median'])} | "
              f"{_pct(o['iqr'][0])}–{_pct(o['iqr'][1])} |" for n, o in r["offline"].items()]
    if t:
        contacts = ", ".join(f"{k} {sum(v):,.0f}" for k, v in t["contacts"].items())
        lines += ["", f"Arm contacts during online training (summed over seeds): {contacts}. TAMP demonstrations "
                  "are planned collision-free (the paper's safety argument)."]
    lines += ["", "Figure: `exp2/success_vs_transitions.png`; numbers: `exp2/success.csv`.\n"]
    return "\n".join(lines)


def _exp3(r: dict) -> str:
    lines = ["## Experiment 3 — long horizon (push-skill success, the paper's Table I)\n",
             _missing(r), "| objects | policy | push success, ours | paper | whole-task success | "
             "whole-task success, replanning | TAMP solved |",
             "|---|---|---|---|---|---|---|"]
    for k, o in r["objects"].items():
        for name, triple in o["push_success"].items():
            key = "scripted" if name == "scripted" else ("ORL" if name.startswith("ORL") else "IL") + "1k"
            paper = PAPER_TABLE_I.get(int(k), {}).get(key)
            task = o["whole_task"][name]
            lines.append(f"| {k} | {name} | {_ci(triple)} | {paper if paper is not None else '—'} | "
                         f"{_pct(task['task_success'])} ({task['executions']} runs) | "
                         f"{_pct(task['task_success_replanning'])} | {_pct(o['tamp_solved'])} |")
    lines += ["", "The paper's numbers are for IL1k / ORL1k; at other scales the paper column compares the same role.",
              "Paper: learned push success with 2 and 3 objects within a few points of the 1-object rate.\n",
              "The push column starts from the instance sets below, which leave out problems whose final push would "
              "start misaligned (an earlier step of the open-loop plan left the block or the base off plan); the "
              "whole task runs every solved problem (BENCHMARKS.md).\n",
              "Whole tasks run open loop, as in the paper, and once more with replanning (beyond the paper): after "
              "a push that leaves its block off plan, the problem is solved again from the observed state "
              "(planners/tiago/replan.py), with a block that tipped onto a side planned as it lies. A replan fails "
              "when a block leans on something or has left the table (the state cannot be planned from) or no plan "
              "is found within the budget; the rest of the plan then runs open loop. Replanning runs with a failed "
              "replan:\n"]
    failed = {k: {name: task["replan_failed"] for name, task in o["whole_task"].items()
                  if not math.isnan(task.get("replan_failed", math.nan))} for k, o in r["objects"].items()}
    lines += [f"- {k}-object tasks: " + ", ".join(f"{name} {_pct(x)} %" for name, x in rates.items())
              for k, rates in failed.items() if rates] or ["- none on record (no replanning runs, or records that predate the reasons)"]
    lines += ["", *(f"- {k}-object set: {o['instances']}" for k, o in r["objects"].items() if "instances" in o)]
    return "\n".join(lines) + "\n"
