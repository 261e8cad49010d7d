"""The learners package stays reusable: it imports nothing from the simulator side."""

from __future__ import annotations

import ast
from pathlib import Path

import learners

FORBIDDEN = ("mjx_tamp", "planners", "models", "mujoco")


def test_learners_import_nothing_from_the_project_or_simulator():
    for path in Path(learners.__path__[0]).glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            for name in names:
                assert name.split(".")[0] not in FORBIDDEN, f"{path.name} imports {name}"
