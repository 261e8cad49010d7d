"""Figures of the experiments (matplotlib, Agg: no display needed)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

BASELINE_STYLES = ("--", ":", "-.")


def band_plot(path: Path, panels: dict[str, dict[str, tuple]], baselines: dict[str, float], xlabel: str,
              ylabel: str = "push success", title: str = "", log_x: bool = False) -> Path:
    """One panel per entry of `panels` ({panel: {line: (x, center, low, high)}}), each line with its
    band, and the `baselines` as horizontal lines in every panel; written as PNG to `path`."""
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4), sharey=True, squeeze=False)
    for ax, (panel, lines) in zip(axes[0], panels.items()):
        for name, (x, center, low, high) in lines.items():
            if len(x) == 1:  # a single point: its interval as an error bar
                ax.errorbar(x, center, yerr=[[center[0] - low[0]], [high[0] - center[0]]], fmt="s", capsize=4, label=name)
                continue
            (line,) = ax.plot(x, center, marker="o" if len(x) < 12 else None, label=name)
            ax.fill_between(x, low, high, color=line.get_color(), alpha=0.2)
        if not lines:
            ax.text(0.5, 0.5, "not run", transform=ax.transAxes, ha="center", va="center", color="0.5")
        for style, (name, value) in zip(BASELINE_STYLES * 3, baselines.items()):
            ax.axhline(value, color="k", linestyle=style, linewidth=1, label=name)
        if log_x:
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())  # labels at powers of ten only: within a decade they overlap
        ax.set_title(panel)
        ax.set_xlabel(xlabel)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel(ylabel)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
