"""Benchmark demonstration collection (`mjx-tamp collect`) for K workers and both push backends.

Each run is a fresh `python -m mjx_tamp.cli collect` subprocess in an empty folder; its CPU time is
the subprocess's rusage after it exits, which includes every worker and search process it started.
Per run: demos/s (wall clock), CPU seconds per problem and per demo, TAMP solve rate, scripted push
success, transitions of the first 100 / 1k / 10k demos (each the dataset that
`--demos n` gives, by construction), and memory: each worker's peak resident set and its growth from
its 3rd problem to its last (parts carry the worker's memory after every problem), and the
collector's own peak. `--stage-problems N` also splits one worker's CPU time per problem into its
stages, in-process: start-up (imports), TAMP solve (Python), Fast Downward (its processes), executing
the plan up to the push, the recorded push on MuJoCo C, finalizing.

GPU machine (16 cores + H100), about 5 minutes:
    PYTHONPATH=$PWD python experiments/bench_collect.py --demos 1000 --workers 16 --backends mujoco mjx \
        --out experiments/results_collect_h100.json
2-core CPU machine:
    PYTHONPATH=$PWD python experiments/bench_collect.py --demos 150 --workers 2 --backends mujoco \
        --out experiments/results_collect_cpu2.json
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PAPER_TRANSITIONS = {100: 8_333, 1_000: 83_342, 10_000: 825_770}


def run_collect(repo: Path, backend: str, workers: int, demos: int, seed: int, mjx_batch: int, keep: Path | None) -> dict:
    out = Path(tempfile.mkdtemp(prefix=f"bench_collect_{backend}_")) if keep is None else keep / f"{backend}_{workers}w"
    cmd = [sys.executable, "-m", "mjx_tamp.cli", "collect", "--demos", str(demos), "--workers", str(workers),
           "--seed", str(seed), "--out", str(out), "--json"]
    if backend != "mujoco":
        cmd += ["--backend", backend, "--mjx-batch", str(mjx_batch)]
    env = _env(repo)
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=repo, env=env, stdout=subprocess.PIPE, text=True)
    stdout = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall_s = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed with status {status}")
    record = json.loads(stdout.strip().splitlines()[-1])
    cpu_s = usage.ru_utime + usage.ru_stime
    result = {
        "backend": backend, "workers": workers, "demos": record["demos"], "problems": record["problems"],
        "wall_s": wall_s, "demos_per_s": record["demos"] / wall_s, "cpu_s": cpu_s,
        "cpu_s_per_problem": cpu_s / record["problems"], "cpu_s_per_demo": cpu_s / record["demos"],
        "solve_rate": record["solve_rate"], "scripted_success_rate": record["scripted_success_rate"],
        "discarded": record["discarded"], "diverged": record.get("diverged", 0),
        "off_table": record.get("off_table", 0),
        "transitions": record["transitions"], "transitions_first": _transitions(out / "demos.hdf5"),
        "collector_cpu_s": record.get("collector_cpu_s"),
        "collector_peak_rss_mb": record.get("collector_peak_rss_mb"), "any_process_peak_rss_mb": usage.ru_maxrss / 1024,
        **_worker_memory(out / "parts"), "solve_time_split": _solve_time_split(out / "parts"),
        **{key: value for key, value in record.items() if key.startswith("mjx_")},
    }
    if keep is None:
        shutil.rmtree(out)
    return result


def _transitions(path: Path) -> dict:
    with h5py.File(path, "r") as f:
        steps = np.array([f[f"data/demo_{i}"].attrs["num_samples"] for i in range(len(f["data"]))])
    return {n: int(steps[:n].sum()) for n in PAPER_TRANSITIONS if len(steps) >= n}


def _worker_memory(parts: Path) -> dict:
    by_worker: dict[int, list[tuple[int, float, float]]] = {}
    for path in sorted(parts.glob("*.npz")):
        with np.load(path) as f:
            if "worker_pid" in f.files:
                by_worker.setdefault(int(f["worker_pid"]), []).append(
                    (int(path.name[:7]), float(f["worker_rss_mb"]), float(f["worker_peak_rss_mb"])))
    if not by_worker:
        return {}
    peaks = [max(r[2] for r in rows) for rows in by_worker.values()]
    growth = [rows[-1][1] - rows[min(2, len(rows) - 1)][1] for rows in (sorted(v) for v in by_worker.values())]
    per_worker = [len(v) for v in by_worker.values()]
    return {"worker_peak_rss_mb": max(peaks), "worker_rss_growth_mb": max(growth),
            "problems_per_worker": [min(per_worker), max(per_worker)]}


def _solve_time_split(parts: Path, slow_s: float = 5.0) -> dict:
    """TAMP solve time [s, wall clock] summed over unsolved problems, problems solved in `slow_s` or
    more, and the rest: the heavy tail that the mean cost per problem hides."""
    split = {name: {"problems": 0, "solve_s": 0.0} for name in ("unsolved", f"solved_over_{slow_s:g}s", "solved_fast")}
    for path in parts.glob("*.npz"):
        with np.load(path) as f:
            t = float(f["solve_time_s"])
            name = "unsolved" if str(f["status"]) == "unsolved" else f"solved_over_{slow_s:g}s" if t >= slow_s else "solved_fast"
        split[name]["problems"] += 1
        split[name]["solve_s"] += t
    return split


def stage_worker(problems: int, seed: int) -> None:
    """In-process: one worker's stages over `problems` problems; prints JSON (self CPU seconds)."""
    t_start = time.process_time()
    from mjx_tamp.collect import problem, push
    from mjx_tamp.collect.collector import CollectConfig, _work
    import planners
    import planners.tiago.executor  # noqa: F401  (imported by the worker on its first problem)
    import mjx_tamp.env.cpu  # noqa: F401

    startup = time.process_time() - t_start
    spent = {"solve": 0.0, "execute_to_push": 0.0, "push_mujoco": 0.0, "finalize": 0.0}

    def timed(module, name, stage):
        fn = getattr(module, name)

        def wrapper(*args, **kwargs):
            t = time.process_time()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[stage] += time.process_time() - t
        setattr(module, name, wrapper)

    timed(planners, "solve", "solve")
    timed(problem, "push_start", "execute_to_push")
    timed(push, "run_push_mujoco", "push_mujoco")
    timed(push, "part_fields", "finalize")
    out = Path(tempfile.mkdtemp(prefix="bench_stages_"))
    (out / "parts").mkdir()
    t_loop = time.process_time()
    for k in range(problems):
        _work(out, CollectConfig(demos=problems, seed=seed), k)
    loop = time.process_time() - t_loop
    shutil.rmtree(out)
    print(json.dumps({"problems": problems, "startup_cpu_s": startup, "self_cpu_s": time.process_time(),
                      "stage_cpu_s": spent, "other_cpu_s": loop - sum(spent.values())}))


def run_stages(repo: Path, problems: int, seed: int) -> dict:
    cmd = [sys.executable, str(Path(__file__).resolve()), "--stage-worker", str(problems), "--seed", str(seed)]
    proc = subprocess.Popen(cmd, cwd=repo, env=_env(repo), stdout=subprocess.PIPE, text=True)
    stdout = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError("the stage worker failed")
    record = json.loads(stdout.strip().splitlines()[-1])
    n = record["problems"]
    fd_cpu = usage.ru_utime + usage.ru_stime - record["self_cpu_s"]  # the search processes
    per_problem = {k: v / n for k, v in record["stage_cpu_s"].items()}
    per_problem["solve_fast_downward_processes"] = fd_cpu / n
    per_problem["other"] = record["other_cpu_s"] / n
    return {"problems": n, "startup_cpu_s": record["startup_cpu_s"], "cpu_s_per_problem": per_problem,
            "total_cpu_s_per_problem": sum(per_problem.values())}


def _env(repo: Path) -> dict:
    """This environment with `repo` first on PYTHONPATH (wheels carried to a GPU machine stay on it)."""
    return os.environ | {"PYTHONPATH": os.pathsep.join(filter(None, [str(repo), os.environ.get("PYTHONPATH")]))}


def _gpu_name() -> str | None:
    try:
        out = subprocess.run(["nvidia-smi", "--query-gpu=name", "--format=csv,noheader"], capture_output=True, text=True)
    except FileNotFoundError:
        return None
    return out.stdout.strip().splitlines()[0] if out.returncode == 0 and out.stdout.strip() else None


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--demos", type=int, default=100)
    p.add_argument("--workers", type=int, nargs="+", default=[2])
    p.add_argument("--backends", nargs="+", choices=("mujoco", "mjx"), default=["mujoco"])
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--mjx-batch", type=int, default=256)
    p.add_argument("--stage-problems", type=int, default=30, help="problems for the per-stage CPU split (0: skip)")
    p.add_argument("--repo", type=Path, default=ROOT, help="the checkout whose collector runs (e.g. an older commit)")
    p.add_argument("--keep", type=Path, help="keep the collections under this folder")
    p.add_argument("--out", type=Path, default=ROOT / "experiments" / f"results_collect_{platform.node()}.json")
    p.add_argument("--stage-worker", type=int, help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.stage_worker is not None:
        return stage_worker(args.stage_worker, args.seed)
    report = {"date": datetime.date.today().isoformat(), "host": platform.node(), "cpu": _cpu_name(),
              "cores": os.cpu_count(), "gpu": _gpu_name(), "command": " ".join(sys.argv), "repo": str(args.repo),
              "load_average_start": os.getloadavg(), "paper_transitions": PAPER_TRANSITIONS, "runs": []}
    if args.stage_problems:
        report["stages"] = run_stages(args.repo, args.stage_problems, args.seed)
        print(json.dumps(report["stages"], indent=1), flush=True)
    for backend in args.backends:
        for workers in args.workers:
            run = run_collect(args.repo, backend, workers, args.demos, args.seed, args.mjx_batch, args.keep)
            report["runs"].append(run)
            print(json.dumps(run), flush=True)
    report["load_average_end"] = os.getloadavg()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(report, indent=2) + "\n")
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
