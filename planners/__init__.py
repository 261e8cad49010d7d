"""TAMP for the TIAGo block tasks: PDDL skills grounded by streams (mink IK, OMPL RRT-Connect,
samplers, MuJoCo collision tests), tasks grounded in-process and planned by Fast Downward's search,
and an adaptive stream solver.

`build_problem(scene) -> Problem` and `solve(problem, budget_s) -> Plan` are the entry points.
"""

from planners.plan import Plan, SolveStats, Step
from planners.problem import Problem
from planners.solver import DEFAULT_BUDGET_S, solve
from planners.tiago.problem import build_problem

__all__ = ["DEFAULT_BUDGET_S", "Plan", "Problem", "SolveStats", "Step", "build_problem", "solve"]
