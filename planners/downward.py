"""Fast Downward as subprocesses (the build shipped by the up-fast-downward package).

`find_plan(domain_pddl, problem_pddl, timeout_s)` translates the task in a long-lived translator
process (planners/fd_translate_worker.py, restarted when needed) and runs the `downward` search
binary, both under one wall-clock limit: a process that would outlast it is killed, so a call never
outlasts its timeout by more than process start-up.

The search is deterministic, so each process keeps the last `PLAN_CACHE_SIZE` solved or unsolvable
answers by the hash of (search, domain, problem) text: the focused solver often poses the very same
optimistic task again, within a problem and across problems of one scene family (with the solver's
canonical object names, 78 % of the calls of 60 one-block problems repeat an earlier text). Timeouts
and errors are not kept.
"""

from __future__ import annotations

import atexit
import hashlib
import importlib.util
import select
import subprocess
import sys
import tempfile
import time
from collections import OrderedDict
from dataclasses import dataclass, replace
from functools import cache
from pathlib import Path

from mjx_tamp.errors import PlanningError

# Lazy weighted A* (w = 3) on the FF heuristic with its preferred operators (FF supports derived
# predicates). Eager weighted A* without preferred operators took minutes on some optimistic tasks.
DEFAULT_SEARCH = ("--evaluator", "h=ff()", "--search", "lazy_wastar([h], preferred=[h], w=3)")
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
    """The `bin` folder of the shipped build: the `downward` search binary and the translator."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise PlanningError("Fast Downward not found: pip install up-fast-downward")
    bin_dir = Path(spec.submodule_search_locations[0]) / "downward" / "builds" / "release" / "bin"
    if not (bin_dir / "downward").exists():
        raise PlanningError(f"the Fast Downward search binary is missing under {bin_dir}: reinstall up-fast-downward")
    return bin_dir


class _Translator:
    """The translator worker process and its one-line protocol."""

    def __init__(self):
        self.proc: subprocess.Popen | None = None

    def translate(self, domain: Path, problem: Path, sas: Path, deadline: float) -> tuple[str, str] | None:
        if self.proc is None or self.proc.poll() is not None:
            worker = Path(__file__).with_name("fd_translate_worker.py")
            self.proc = subprocess.Popen(
                [sys.executable, "-I", "-S", str(worker), str(downward_bin_dir())],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, bufsize=1,
            )
        self.proc.stdin.write(f"{domain}\t{problem}\t{sas}\n")
        self.proc.stdin.flush()
        remaining = deadline - time.perf_counter()
        ready, _, _ = select.select([self.proc.stdout], [], [], max(remaining, 0.0))
        if not ready:
            self.close()
            return "timeout", f"translator killed after {max(remaining, 0.0):.2f} s"
        answer = self.proc.stdout.readline().strip()
        if answer == "ok":
            return None
        self.close()
        return "error", answer or "translator exited"

    def close(self) -> None:
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc = None


_TRANSLATOR = _Translator()
atexit.register(_TRANSLATOR.close)
_PLAN_CACHE: OrderedDict[bytes, TaskPlanResult] = OrderedDict()  # least recently used first


def find_plan(domain_pddl: str, problem_pddl: str, timeout_s: float, search: tuple[str, ...] = DEFAULT_SEARCH) -> TaskPlanResult:
    """Plan with Fast Downward within `timeout_s` [s] of wall-clock time (a repeated task: from the cache)."""
    start = time.perf_counter()
    key = hashlib.sha1("\0".join((*search, domain_pddl, problem_pddl)).encode()).digest()
    if key in _PLAN_CACHE:
        _PLAN_CACHE.move_to_end(key)
        return replace(_PLAN_CACHE[key], time_s=time.perf_counter() - start, cached=True)
    result = _search(domain_pddl, problem_pddl, timeout_s, search, start)
    if result.status in ("solved", "unsolvable"):
        _PLAN_CACHE[key] = result
        if len(_PLAN_CACHE) > PLAN_CACHE_SIZE:
            _PLAN_CACHE.popitem(last=False)
    return result


def _search(domain_pddl: str, problem_pddl: str, timeout_s: float, search: tuple[str, ...], start: float) -> TaskPlanResult:
    bin_dir = downward_bin_dir()
    with tempfile.TemporaryDirectory(prefix="mjx_tamp_fd_") as tmp:
        tmp_dir = Path(tmp)
        (tmp_dir / "domain.pddl").write_text(domain_pddl)
        (tmp_dir / "problem.pddl").write_text(problem_pddl)
        status = _TRANSLATOR.translate(tmp_dir / "domain.pddl", tmp_dir / "problem.pddl", tmp_dir / "task.sas", start + timeout_s)
        if status is not None:
            return _finish(status, start, "translator")
        with open(tmp_dir / "task.sas") as sas:
            search_cmd = [str(bin_dir / "downward"), *search, "--internal-plan-file", "plan.txt"]
            status = _run(search_cmd, tmp_dir, start + timeout_s, stdin=sas)
        if status is not None:
            return _finish(status, start, "search")
        steps, cost = _read_plan(tmp_dir / "plan.txt")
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
