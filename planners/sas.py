"""Fast Downward's SAS input (format version 3) for a ground task: one binary variable per fluent atom
(value 0: true, 1: false), one per derived atom (axiom layer 0, false by default), an operator per
ground action named "<action> <args>" (the search writes its plan as "(<action> <args>)"), a rule per
ground axiom, and the action costs as the metric. No mutex groups: the search does not need them.
`rename` maps object names (the solver's canonical names), so equal tasks give equal text. Inside a
solve, rendering raises planners.deadline.BudgetSpent once the solver's deadline has passed."""

from __future__ import annotations

from planners.deadline import check
from planners.grounding import GroundTask
from planners.pddl import Atom

TRUE, FALSE = 0, 1


def render(task: GroundTask, rename: dict[str, str] | None = None) -> str:
    if not task.reachable:
        raise ValueError("the task's goal is not reachable: there is no search task to write")
    rename = rename or {}

    def name(pred: str, args: tuple[str, ...]) -> str:
        return " ".join((pred, *(rename.get(a, a) for a in args)))

    var: dict[Atom, int] = {atom: i for i, atom in enumerate((*task.fluents, *task.derived))}
    lines = ["begin_version", "3", "end_version", "begin_metric", "1", "end_metric", str(len(var))]
    for atom, i in var.items():
        text = name(atom.pred, atom.args)
        lines += ["begin_variable", f"var{i}", "-1" if i < len(task.fluents) else "0", "2", f"Atom {text}",
                  f"NegatedAtom {text}", "end_variable"]
    lines += ["0", "begin_state"]
    lines += [str(TRUE if atom in task.init else FALSE) for atom in var]
    lines += ["end_state", "begin_goal", str(len(task.goal))]
    lines += [f"{var[a]} {TRUE if positive else FALSE}" for a, positive in task.goal]
    lines += ["end_goal", str(len(task.actions))]
    for action, cost in zip(task.actions, task.costs):
        check()
        # conditions on atoms that are never true hold when negated (the only way they are left here)
        pre = {var[a]: TRUE if positive else FALSE for a, positive in action.pre if a in var}
        post = {var[a]: FALSE for a in action.delete if a in var} | {var[a]: TRUE for a in action.add}
        effects = {v: value for v, value in post.items() if pre.get(v) != value}
        prevail = [f"{v} {value}" for v, value in pre.items() if v not in effects]
        lines += ["begin_operator", name(action.name, action.args), str(len(prevail)), *prevail, str(len(effects))]
        lines += [f"0 {v} {pre.get(v, -1)} {value}" for v, value in effects.items()]
        lines += [str(cost), "end_operator"]
    lines.append(str(len(task.axioms)))
    for axiom in task.axioms:
        lines += ["begin_rule", str(len(axiom.body)), *(f"{var[a]} {TRUE}" for a in axiom.body),
                  f"{var[axiom.head]} {FALSE} {TRUE}", "end_rule"]
    return "\n".join(lines) + "\n"
