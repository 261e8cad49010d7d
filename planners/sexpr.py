"""S-expressions: the PDDL surface syntax as nested lists of lower-case strings."""

from __future__ import annotations

import re

from mjx_tamp.errors import PlanningError

SExpr = str | list["SExpr"]

_TOKEN = re.compile(r"\(|\)|[^\s()]+")


def parse(text: str) -> SExpr:
    """Parse one s-expression; `;` starts a comment to the end of the line. Names are lower-cased."""
    text = "\n".join(line.split(";", 1)[0] for line in text.lower().splitlines())
    stack: list[list[SExpr]] = [[]]
    for token in _TOKEN.findall(text):
        if token == "(":
            stack.append([])
        elif token == ")":
            if len(stack) == 1:
                raise PlanningError("unbalanced ')' in PDDL text: remove the extra parenthesis")
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(token)
    if len(stack) != 1:
        raise PlanningError(f"PDDL text ends with {len(stack) - 1} unclosed '(': close them")
    if len(stack[0]) != 1:
        raise PlanningError(f"expected one top-level s-expression, found {len(stack[0])}")
    return stack[0][0]


def keyword_sections(items: list[SExpr]) -> dict[str, SExpr]:
    """Map `:key value` pairs of a flat list (as in a stream declaration) to a dict."""
    if len(items) % 2:
        raise PlanningError(f"keywords and values do not pair up in {items}")
    sections = {}
    for key, value in zip(items[::2], items[1::2]):
        if not (isinstance(key, str) and key.startswith(":")):
            raise PlanningError(f"expected a :keyword, got {key!r}")
        sections[key] = value
    return sections
