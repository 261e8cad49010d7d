"""Experiment 2 (sample efficiency): online TQC + HER against ORL (BCQ) trained offline on each dataset
size, success vs environment transitions (median and interquartile range over seeds).

TQC's x is its environment interactions (episodes × horizon per seed); an offline policy's x is the
number of transitions in its dataset, at the checkpoint Experiment 1 chose (best median success).
Writes exp2/success.csv, exp2/success_vs_transitions.png and exp2/results.json (with the arm's
contacts with the table and the objects during online training). Policies the workspace may not train
and holds no evaluation of are listed under "missing" (and "tqc" is then None).
"""

from __future__ import annotations

import json

from experiments.exp1 import chosen_epoch
from experiments.plots import band_plot
from experiments.stages import TQC, Workspace, config_name, per_seed_rates, write_csv
from experiments.stats import quartiles


def run(ws: Workspace) -> dict:
    s = ws.scale
    out = ws.root / "exp2"
    out.mkdir(exist_ok=True)
    instances = ws.instances(1)
    rows, lines, offline, missing = [], {}, {}, []
    online = ws.tqc(instances)
    if online is None:
        missing.append(TQC)
        tqc_results = None
    else:
        rows, line, tqc_results = _tqc(*online, s.tqc_seeds)
        lines["TQC + HER (online)"] = line
    for n in s.demo_sizes:
        name = config_name("bcq", n)
        evaluation = ws.learned("bcq", n, instances)
        if evaluation is None:
            missing.append(name)
            continue
        epoch = chosen_epoch(evaluation)
        rates = per_seed_rates(evaluation)[evaluation.epochs.index(epoch)]
        transitions = ws.demo_stats(n)["transitions"]
        q = quartiles(rates[None])[0]
        offline[name] = {"transitions": transitions, "epoch": epoch, "median": q[0], "iqr": q[1:].tolist()}
        lines[f"{name} (offline, epoch {epoch})"] = ([transitions], [q[0]], [q[1]], [q[2]])
        rows += [(name, transitions, seed, rate) for seed, rate in enumerate(rates)]
    scripted = float(per_seed_rates(ws.scripted(instances)).mean())
    write_csv(out / "success.csv", ("policy", "transitions", "seed", "success_rate"), rows)
    band_plot(out / "success_vs_transitions.png", {"push success vs environment transitions": lines},
              {"scripted push": scripted}, xlabel="environment transitions (per seed)",
              title=f"Experiment 2 ({s.name} scale; median and IQR over seeds)", log_x=True)
    results = {"scale": s.name, "scripted_push_success": scripted, "offline": offline, "tqc": tqc_results,
               "missing": missing}
    (out / "results.json").write_text(json.dumps(results, indent=2) + "\n")
    return results


def _tqc(evaluation, run_dir, seeds: int) -> tuple[list, tuple, dict]:
    """CSV rows, plot line and results of TQC's checkpoints; x = interactions per seed."""
    horizon = json.loads((run_dir / "config.json").read_text())["horizon"]
    rates = per_seed_rates(evaluation)
    x = [episodes * horizon for episodes in evaluation.epochs]
    rows = [("tqc", xc, seed, rate) for c, xc in enumerate(x) for seed, rate in enumerate(rates[c])]
    q = quartiles(rates)
    results = {"seeds": seeds, "interactions": x, "median": q[:, 0].tolist(), "iqr": q[:, 1:].tolist(),
               "final_median": float(q[-1, 0]), "best_median": float(q[:, 0].max()),
               "contacts": _arm_contacts(run_dir, seeds)}
    return rows, (x, *q.T), results


def _arm_contacts(run_dir, seeds: int) -> dict[str, list[float]]:
    """Per-seed totals over the run of the arm's contact counts (control steps and episodes)."""
    from mjx_tamp.online.fit import metric_totals

    return {k: v for k, v in metric_totals(run_dir / "metrics.csv", seeds).items() if "arm_" in k}
