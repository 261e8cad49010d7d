"""Shared output helpers: every command prints either a human summary or one JSON object."""

from __future__ import annotations

import json
import sys
from typing import Any


def add_json_flag(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print one machine-readable JSON object")


def emit(args, record: dict[str, Any], human: str) -> None:
    """Print `record` as JSON when `--json` was given, otherwise the human-readable text."""
    if getattr(args, "json", False):
        out = getattr(args, "stdout", sys.stdout)  # the real stdout (mjx_tamp.cli.main sends other prints to stderr)
        json.dump(record, out, default=_to_builtin)
        out.write("\n")
    else:
        print(human)


def _to_builtin(value: Any) -> Any:
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"cannot write {type(value).__name__} as JSON")
