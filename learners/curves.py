"""Per-seed curves as PNG (matplotlib, Agg): the median over seeds as a line, the range over seeds as a band.

`plot_history` draws columns of a History CSV (learners/history.py: one row per epoch and seed);
`plot_seed_curves` draws arrays. Files are replaced atomically, so a PNG refreshed during training is
never seen half written.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

PANEL_SIZE_IN = (6.0, 3.6)


def read_history(csv_path: str | Path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(epochs (E,), {column: (E, S)}) of a History CSV with every seed in every epoch."""
    with Path(csv_path).open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return np.zeros(0, int), {}
    epochs = sorted({int(r["epoch"]) for r in rows})
    seeds = 1 + max(int(r["seed"]) for r in rows)
    at = {e: i for i, e in enumerate(epochs)}
    columns = {}
    for name in rows[0]:
        if name in ("epoch", "seed"):
            continue
        values = np.full((len(epochs), seeds), np.nan)
        for r in rows:
            values[at[int(r["epoch"])], int(r["seed"])] = float(r[name])
        columns[name] = values
    return np.asarray(epochs), columns


def plot_history(csv_path: str | Path, png_path: str | Path, panels: dict[str, tuple[str, ...]],
                 xlabel: str = "epoch", title: str = "") -> Path | None:
    """One panel per entry of `panels` (y label → CSV columns); columns the CSV lacks are left out.

    Returns the PNG path, or None when the CSV holds no rows or none of the columns yet."""
    x, columns = read_history(csv_path)
    chosen = {label: {name: columns[name] for name in names if name in columns} for label, names in panels.items()}
    chosen = {label: curves for label, curves in chosen.items() if curves}
    if len(x) == 0 or not chosen:
        return None
    return plot_seed_curves(png_path, x, chosen, xlabel, title)


def plot_seed_curves(png_path: str | Path, x: np.ndarray, panels: dict[str, dict[str, np.ndarray]],
                     xlabel: str, title: str = "") -> Path:
    """panels: y label → {curve label → values (len(x), seeds)}; one panel under the other."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    fig = Figure(figsize=(PANEL_SIZE_IN[0], PANEL_SIZE_IN[1] * len(panels)), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(panels), 1, squeeze=False, sharex=True)[:, 0]
    for ax, (ylabel, curves) in zip(axes, panels.items()):
        for label, values in curves.items():
            values = np.asarray(values, float).reshape(len(x), -1)
            seeds = values.shape[1]
            (line,) = ax.plot(x, np.nanmedian(values, axis=1), marker="." if len(x) < 30 else None,
                              label=label if seeds == 1 else f"{label}: median of {seeds} seeds, band min–max")
            if seeds > 1:
                ax.fill_between(x, np.nanmin(values, axis=1), np.nanmax(values, axis=1), color=line.get_color(),
                                alpha=0.2, linewidth=0)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    axes[-1].set_xlabel(xlabel)
    axes[-1].xaxis.set_major_locator(MaxNLocator(integer=True))
    if title:
        fig.suptitle(title)
    path = Path(png_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp.png")
    fig.savefig(tmp, dpi=100)
    tmp.replace(path)
    return path
