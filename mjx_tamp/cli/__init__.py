"""The `mjx-tamp` command line: one entry point, one module per sub-command.

Each sub-command module defines `register(subparsers)`, which adds its parser and sets
`func(args) -> int` (the exit code). Every command takes `--json`.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import sys

from mjx_tamp.errors import MjxTampError

# Sub-command modules under mjx_tamp.cli, in the order `--help` lists them.
COMMANDS = ("quickstart", "scene", "plan", "collect", "dataset", "instances", "train", "evaluate", "experiment", "render")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mjx-tamp", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True)
    for name in COMMANDS:
        importlib.import_module(f"mjx_tamp.cli.{name}").register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from learners.errors import LearnerError

    args.stdout = sys.stdout
    try:
        if getattr(args, "json", False):  # stdout holds the one JSON object: anything else a library prints goes to stderr
            with contextlib.redirect_stdout(sys.stderr):
                return int(args.func(args))
        return int(args.func(args))
    except (MjxTampError, LearnerError) as err:
        print(f"mjx-tamp {args.command}: error: {err}", file=sys.stderr)
        return 2
