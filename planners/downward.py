"""Fast Downward's search as a subprocess (the build shipped by the up-fast-downward package).

`find_plan(task, timeout_s)` writes the ground task as SAS (planners.sas; the solver grounds it
itself, so Fast Downward's Python translator, which took about two thirds of a 3-block solve, never
runs) and runs the `downward` search binary under a wall-clock limit: a search that would outlast it
is killed, so a call never outlasts its timeout by more than process start-up.

Each process keeps the last `PLAN_CACHE_SIZE` solved or unsolvable answers by the hash of (search,
SAS) text (the search is deterministic but for the improving phase's time limit): the focused
solver often poses the very same optimistic task again, within a problem and across problems of one
scene family (the solver's canonical object names make equal tasks equal text). Timeouts and errors
are not kept.
"""

from __future__ import annotations

import hashlib
import importlib.util
import subprocess
import tempfile
import time
from collections import OrderedDict
from dataclasses import dataclass, replace
from functools import cache
from pathlib import Path

from mjx_tamp.errors import PlanningError
from planners import sas
from planners.grounding import GroundTask

# Lazy weighted A* (w = 3) on the FF heuristic with its preferred operators (FF supports derived
# predicates), then eager weighted A* (w = 3, no preferred operators) for at most IMPROVE_S [s],
# pruned by the first plan's cost, for a cheaper plan. Eager weighted A* alone took minutes on some
# optimistic tasks; the lazy search's plan can be far dearer than need be: 365 where the eager one
# finds 22 on a 3-block task whose failed streams made that plan dear, and the solver then calls
# the failing streams again. (Eager with w = 1 for 0.5 s found cheaper plans, but its time lost
# 4-block problems; BENCHMARKS, TAMP.)
IMPROVE_S = 0.15
DEFAULT_SEARCH = ("--evaluator", "h=ff()", "--search",
                  f"iterated([lazy_wastar([h], preferred=[h], w=3), eager_wastar([h], w=3, max_time={IMPROVE_S})], "
                  "repeat_last=false)")
SEARCH_UNSOLVABLE = (11, 12)  # Fast Downward exit codes: unsolvable (incomplete / complete search)
PLAN_CACHE_SIZE = 4096  # answers kept per process (a few MB; memory stays flat over long collections)


@dataclass(frozen=True)
class TaskPlanResult:
    status: str  # "solved", "unsolvable", "timeout" or "error"
    steps: tuple[tuple[str, tuple[str, ...]], ...] = ()
    cost: int | None = None
    time_s: float = 0.0
    message: str = ""
    cached: bool = False  # the answer of an earlier identical call

    @property
    def solved(self) -> bool:
        return self.status == "solved"


@cache
def downward_bin_dir() -> Path:
    """The `bin` folder of the shipped build, which holds the `downward` search binary."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise PlanningError("Fast Downward not found: pip install up-fast-downward")
    bin_dir = Path(spec.submodule_search_locations[0]) / "downward" / "builds" / "release" / "bin"
    if not (bin_dir / "downward").exists():
        raise PlanningError(f"the Fast Downward search binary is missing under {bin_dir}: reinstall up-fast-downward")
    return bin_dir


_PLAN_CACHE: OrderedDict[bytes, TaskPlanResult] = OrderedDict()  # least recently used first


def find_plan(task: GroundTask, timeout_s: float, rename: dict[str, str] | None = None,
              search: tuple[str, ...] = DEFAULT_SEARCH) -> TaskPlanResult:
    """Plan with Fast Downward's search within `timeout_s` [s] of wall-clock time (a repeated task: from
    the cache; a goal that is not relaxed-reachable: unsolvable without a search; no time left: a
    timeout before writing the task; the solver's deadline passing while it is written: BudgetSpent).
    `rename`: object names to write the task with (planners.sas)."""
    start = time.perf_counter()
    if not task.reachable:
        return TaskPlanResult("unsolvable", time_s=time.perf_counter() - start, message="goal not reachable")
    if timeout_s <= 0:
        return TaskPlanResult("timeout", message="no time left")
    text = sas.render(task, rename)
    key = hashlib.sha1("\0".join((*search, text)).encode()).digest()
    if key in _PLAN_CACHE:
        _PLAN_CACHE.move_to_end(key)
        return replace(_PLAN_CACHE[key], time_s=time.perf_counter() - start, cached=True)
    result = _search(text, timeout_s, search, start)
    if result.status in ("solved", "unsolvable"):
        _PLAN_CACHE[key] = result
        if len(_PLAN_CACHE) > PLAN_CACHE_SIZE:
            _PLAN_CACHE.popitem(last=False)
    return result


def _search(sas_text: str, timeout_s: float, search: tuple[str, ...], start: float) -> TaskPlanResult:
    with tempfile.TemporaryDirectory(prefix="mjx_tamp_fd_") as tmp:
        tmp_dir = Path(tmp)
        (tmp_dir / "task.sas").write_text(sas_text)
        with open(tmp_dir / "task.sas") as stdin:
            command = [str(downward_bin_dir() / "downward"), *search, "--internal-plan-file", "plan.txt"]
            status = _run(command, tmp_dir, start + timeout_s, stdin=stdin)
        plan = _last_plan(tmp_dir)
        if status is not None and not (status[0] == "timeout" and plan.exists()):  # killed while improving: keep
            return _finish(status, start, "search")
        steps, cost = _read_plan(plan)
    return TaskPlanResult("solved", steps, cost, time.perf_counter() - start)


def _run(cmd, cwd: Path, deadline: float, stdin=None) -> tuple[str, str] | None:
    """Run `cmd` until `deadline`; None on success, else (status, message)."""
    remaining = deadline - time.perf_counter()
    if remaining <= 0:
        return "timeout", "no time left"
    try:
        proc = subprocess.run(cmd, cwd=cwd, stdin=stdin, capture_output=True, text=True, timeout=remaining)
    except subprocess.TimeoutExpired:
        return "timeout", f"killed after {remaining:.2f} s"
    if proc.returncode == 0:
        return None
    if proc.returncode in SEARCH_UNSOLVABLE:
        return "unsolvable", "search space exhausted"
    tail = (proc.stdout + proc.stderr).strip().splitlines()[-5:]
    return "error", f"exit code {proc.returncode}: " + " | ".join(tail)


def _finish(status: tuple[str, str], start: float, stage: str) -> TaskPlanResult:
    kind, message = status
    return TaskPlanResult(kind, time_s=time.perf_counter() - start, message=f"{stage}: {message}")


def _last_plan(folder: Path) -> Path:
    """The cheapest plan: an iterated search writes plan.txt.1, plan.txt.2, …, each cheaper than the one before."""
    numbered = sorted(folder.glob("plan.txt.*"), key=lambda p: int(p.suffix[1:]))
    return numbered[-1] if numbered else folder / "plan.txt"


def _read_plan(path: Path) -> tuple[tuple[tuple[str, tuple[str, ...]], ...], int | None]:
    steps, cost = [], None
    for line in path.read_text().splitlines():
        line = line.strip()
        if line.startswith(";"):
            if "cost =" in line:
                cost = int(line.split("=")[1].split()[0])
            continue
        if line:
            name, *args = line.strip("()").split()
            steps.append((name, tuple(args)))
    return tuple(steps), cost
