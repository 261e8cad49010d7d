"""Experiment 1 (dataset size): IL (BC-RNN) and ORL (BCQ) trained on each dataset size, every
checkpoint of every seed evaluated on the same instances, against the scripted push.

Writes exp1/success.csv (every checkpoint × seed), exp1/summary.csv (median and 90 % bootstrap CI over
seeds per checkpoint), exp1/success_vs_epoch.png and exp1/results.json. Configurations the workspace
may not train and holds no evaluation of are listed under "missing".
"""

from __future__ import annotations

import json

import numpy as np

from experiments.plots import band_plot
from experiments.stages import LEARNERS, Workspace, config_name, per_seed_rates, size_label, write_csv
from experiments.stats import median_ci, median_ci_rows


SUCCESS_COLUMNS = ("config", "algo", "demos", "epoch", "seed", "success_rate")  # exp1/success.csv


def chosen_epoch(evaluation) -> int:
    """The checkpoint with the highest median success over seeds (the earliest of ties)."""
    medians = np.median(per_seed_rates(evaluation), axis=1)
    return int(evaluation.epochs[int(np.argmax(medians))])


def plot_success(path, curves: dict[str, tuple], baselines: dict[str, float], title: str):
    """Success vs epoch, one panel per learner (IL, ORL): `curves` maps a configuration's name to
    (algo, epochs, [C, 3] median and 90 % CI rows); `baselines` are horizontal lines."""
    panels = {label: {name: (epochs, *np.asarray(stats).T) for name, (a, epochs, stats) in curves.items() if a == algo}
              for algo, label in LEARNERS}
    return band_plot(path, panels, baselines, xlabel="epoch", title=title)


def run(ws: Workspace) -> dict:
    s = ws.scale
    out = ws.root / "exp1"
    out.mkdir(exist_ok=True)
    instances = ws.instances(1)
    scripted_rate = float(per_seed_rates(ws.scripted(instances)).mean())
    results = {"scale": s.name, "instances": s.instances, "seeds": s.seeds, "configs": {}, "missing": [],
               "scripted_push_success": scripted_rate}
    rows, summary, curves, sizes = [], [], {}, set()
    for algo, _ in LEARNERS:
        for n in s.demo_sizes:
            name = config_name(algo, n)
            evaluation = ws.learned(algo, n, instances)
            if evaluation is None:
                results["missing"].append(name)
                continue
            sizes.add(n)
            rates = per_seed_rates(evaluation)
            stats = median_ci_rows(rates, s.bootstrap)
            curves[name] = (algo, evaluation.epochs, stats)
            for c, epoch in enumerate(evaluation.epochs):
                rows += [(name, algo, n, epoch, seed, rate) for seed, rate in enumerate(rates[c])]
                summary.append((name, epoch, *stats[c]))
            best = chosen_epoch(evaluation)
            results["configs"][name] = {
                "algo": algo, "demos": n, "epochs": evaluation.epochs, "median": stats[:, 0].tolist(),
                "ci90": stats[:, 1:].tolist(), "chosen_epoch": best,
                "at_chosen": median_ci(rates[evaluation.epochs.index(best)], s.bootstrap),
                "at_epoch_500": (median_ci(rates[evaluation.epochs.index(500)], s.bootstrap)
                                 if 500 in evaluation.epochs else None),
                "final": median_ci(rates[-1], s.bootstrap), "final_epoch": evaluation.epochs[-1],
                "physics_failures": int(evaluation.failed.sum()),
            }
    datasets = {n: ws.demo_stats(n) for n in sorted(sizes)}
    results["transitions"] = {size_label(n): d["transitions"] for n, d in datasets.items()}
    results["collection_scripted_push_success"] = datasets[max(sizes)]["scripted_success_rate"] if sizes else None
    baselines = {"scripted push (instances)": scripted_rate}
    if sizes:
        baselines["scripted push (collection)"] = results["collection_scripted_push_success"]
    write_csv(out / "success.csv", SUCCESS_COLUMNS, rows)
    write_csv(out / "summary.csv", ("config", "epoch", "median", "ci90_low", "ci90_high"), summary)
    plot_success(out / "success_vs_epoch.png", curves, baselines,
                 title=f"Experiment 1: dataset size ({s.name} scale; median, 90% CI over {s.seeds} seeds)")
    (out / "results.json").write_text(json.dumps(results, indent=2) + "\n")
    return results
