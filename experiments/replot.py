"""Experiment 1's figure again from `exp1/success.csv` files, e.g. of configurations trained in
different folders or on different machines, whose evaluations are not at hand together.

    python -m experiments.replot RUN_A/exp1/success.csv RUN_B/exp1/success.csv:IL10k \
        --baseline 'scripted push=0.95' --out exp1.png

`FILE:NAMES` takes only those configurations (comma-separated) from FILE; a configuration found in
two of the chosen files is an error. A line that stops before `--epochs` says so in its label.
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import numpy as np

from experiments.exp1 import SUCCESS_COLUMNS, plot_success
from experiments.stats import median_ci_rows
from mjx_tamp.errors import MjxTampError


def read_success(spec: str) -> dict[str, tuple[str, list[int], np.ndarray]]:
    """`FILE[:NAMES]` → config → (algo, epochs, rates [C, S]), every checkpoint with every seed."""
    path, _, names = spec.partition(":")
    wanted = {n.strip() for n in names.split(",") if n.strip()} or None
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if tuple(reader.fieldnames or ()) != SUCCESS_COLUMNS:
            raise MjxTampError(f"{path}: columns {reader.fieldnames}, expected {list(SUCCESS_COLUMNS)} "
                               "(an exp1/success.csv)")
        table, algos, seen = defaultdict(dict), {}, set()
        for row in reader:
            name = row["config"]
            seen.add(name)
            if wanted is None or name in wanted:
                key = (int(row["epoch"]), int(row["seed"]))
                if key in table[name]:
                    raise MjxTampError(f"{path}: {name} has two rows for epoch {key[0]}, seed {key[1]}")
                algos[name] = row["algo"]
                table[name][key] = float(row["success_rate"])
    if wanted is not None and (absent := wanted - seen):
        raise MjxTampError(f"{path} holds no configuration {', '.join(sorted(absent))}; it holds "
                           f"{', '.join(sorted(seen)) or 'none'}")
    curves = {}
    for name, cells in table.items():
        epochs = sorted({e for e, _ in cells})
        seeds = sorted({s for _, s in cells})
        if len(cells) != len(epochs) * len(seeds):
            raise MjxTampError(f"{path}: {name} lacks some seed at some epoch ({len(cells)} of "
                               f"{len(epochs)} × {len(seeds)} rows)")
        curves[name] = (algos[name], epochs, np.array([[cells[e, s] for s in seeds] for e in epochs]))
    return curves


def replot(specs: list[str], out: Path, baselines: dict[str, float], epochs: int, bootstrap: int = 2000) -> Path:
    """Experiment 1's figure of the configurations in `specs` (read_success), to `out`."""
    curves, source = {}, {}
    for spec in specs:
        for name, curve in read_success(spec).items():
            if name in curves:
                raise MjxTampError(f"{name} is in {source[name]} and {spec}: choose one with FILE:NAMES")
            curves[name], source[name] = curve, spec
    seeds = sorted({rates.shape[1] for _, _, rates in curves.values()})
    lines = {}
    for name, (algo, eps, rates) in curves.items():
        label = name if eps[-1] >= epochs else f"{name} (to epoch {eps[-1]})"
        lines[label] = (algo, eps, median_ci_rows(rates, bootstrap))
    title = f"Experiment 1: dataset size (median, 90% CI over {'/'.join(map(str, seeds))} seeds)"
    return plot_success(out, lines, baselines, title)


def _baseline(text: str) -> tuple[str, float]:
    name, sep, value = text.rpartition("=")
    try:
        if sep and name:
            return name, float(value)
    except ValueError:
        pass
    raise argparse.ArgumentTypeError(f"--baseline takes NAME=RATE (e.g. 'scripted push=0.95'), got {text!r}")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", nargs="+", help="exp1/success.csv files, each FILE or FILE:NAME,NAME")
    parser.add_argument("--out", type=Path, required=True, help="the PNG to write")
    parser.add_argument("--baseline", type=_baseline, action="append", default=[], metavar="NAME=RATE")
    parser.add_argument("--epochs", type=int, default=2000, help="the protocol's last epoch (default 2000)")
    args = parser.parse_args(argv)
    try:
        print(replot(args.csv, args.out, dict(args.baseline), args.epochs))
    except (MjxTampError, OSError) as err:
        parser.exit(2, f"{parser.prog}: error: {err}\n")


if __name__ == "__main__":
    main()
