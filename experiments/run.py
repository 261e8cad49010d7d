"""Run experiments by name in one folder of one scale, then write REPORT.md.

    python -m experiments.run exp1 exp2 exp3 --scale paper --out results/paper
(the same as `mjx-tamp experiment ...`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from experiments import exp1, exp2, exp3
from experiments.report import write_report
from experiments.scales import SCALES, with_overrides
from experiments.stages import Workspace

EXPERIMENTS = {"exp1": exp1.run, "exp2": exp2.run, "exp3": exp3.run}


def run_experiments(names: list[str], scale: str, out: str | Path, progress: bool = True,
                    overrides: dict[str, str] | None = None, runs: list[str] | None = None,
                    follow: list[str] | None = None, follow_group: int = 8) -> dict:
    """Results of each experiment in `names` ("all" = every one) and the report's path; `overrides`
    replace fields of the scale (experiments.scales.with_overrides); `runs`: the configurations this
    call may train (None: all; see experiments.stages). `follow`: first evaluate these configurations'
    checkpoints as other calls train them (Workspace.follow, `follow_group` per program call); such a
    call trains nothing."""
    from mjx_tamp.errors import MjxTampError

    if follow is not None and runs is not None:
        raise MjxTampError("a call that follows other calls' training trains nothing: leave out --runs")
    names = list(EXPERIMENTS) if "all" in names else names
    ws = Workspace(out, with_overrides(SCALES[scale], overrides or {}), progress, [] if follow is not None else runs)
    if follow is not None:
        ws.follow(follow, follow_group)
    results = {name: EXPERIMENTS[name](ws) for name in names}
    return {"results": results, "report": str(write_report(ws.root)), "out": str(ws.root)}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("experiments", nargs="+", choices=[*EXPERIMENTS, "all"])
    parser.add_argument("--scale", choices=sorted(SCALES), default="smoke")
    parser.add_argument("--out", required=True)
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=JSON", help="override a scale field")
    parser.add_argument("--runs", type=parse_runs, help="configurations this call may train, e.g. ORL100,TQC or none")
    parser.add_argument("--follow", type=parse_runs, help="evaluate these configurations as other calls train them")
    parser.add_argument("--follow-group", type=int, default=8, help="checkpoints per evaluation call while following")
    args = parser.parse_args(argv)
    print(run_experiments(args.experiments, args.scale, args.out, overrides=parse_sets(args.set),
                          runs=args.runs, follow=args.follow, follow_group=args.follow_group)["report"])


def parse_runs(text: str) -> list[str]:
    """'IL100,ORL1k' → ['IL100', 'ORL1k']; 'none' → [] (assemble from what the folder holds)."""
    return [] if text.strip() == "none" else [name.strip() for name in text.split(",") if name.strip()]


def parse_sets(items: list[str]) -> dict[str, str]:
    from mjx_tamp.errors import MjxTampError

    bad = [item for item in items if "=" not in item]
    if bad:
        raise MjxTampError(f"--set takes FIELD=JSON, got {bad}")
    return dict(item.split("=", 1) for item in items)


if __name__ == "__main__":
    main()
