"""The README's main job, on a CPU in minutes: build a scene, solve a TAMP problem, collect a small
demonstration set, train BC-RNN and BCQ briefly, evaluate them against the scripted push in MJX, and
write a plot, a summary table and REPORT.md (experiments.scales.QUICKSTART; no downloads)."""

from __future__ import annotations

import time
from pathlib import Path

from experiments import exp1
from experiments.report import write_report
from experiments.scales import QUICKSTART
from experiments.stages import Workspace


def quickstart(out: str | Path, progress: bool = True, log=print) -> dict:
    from models import SceneConfig, build_scene
    from planners import build_problem, solve

    start = time.perf_counter()
    ws = Workspace(out, QUICKSTART, progress)
    scene = build_scene(SceneConfig(n_objects=1, seed=0))
    model = scene.model()
    log(f"[1/5] scene: TIAGo, table, {len(scene.objects)} block; nq {model.nq}, nv {model.nv}, ngeom {model.ngeom}")
    _snapshot(scene, ws.root / "scene.png", log)
    plan = solve(build_problem(scene), budget_s=QUICKSTART.budget_s)
    log(f"[2/5] TAMP: {'solved' if plan.solved else 'not solved'} in {plan.solve_time_s:.2f} s: {' → '.join(plan.skills)}")
    stats = ws.demo_stats(QUICKSTART.demo_sizes[0])
    log(f"[3/5] demonstrations: {stats['demos']} demos, {stats['transitions']} transitions "
        f"({stats['demos_per_s']:.2f} demos/s this call); scripted push {100 * stats['scripted_success_rate']:.0f} %")
    log("[4/5] training BC-RNN and BCQ, evaluating every checkpoint against the scripted push (MJX) ...")
    results = exp1.run(ws)
    report = write_report(ws.root)
    table = ws.root / "exp1" / "summary.csv"
    log(f"[5/5] scripted push {100 * results['scripted_push_success']:.0f} %; "
        + ", ".join(f"{n} {100 * c['final'][0]:.0f} %" for n, c in results["configs"].items())
        + f" (final checkpoint, median of {QUICKSTART.seeds} seeds)")
    log(f"plot {ws.root / 'exp1' / 'success_vs_epoch.png'}, table {table}, report {report}")
    return {"out": str(ws.root), "report": str(report), "plot": str(ws.root / "exp1" / "success_vs_epoch.png"),
            "table": str(table), "exp1": results, "plan_skills": plan.skills, "seconds": time.perf_counter() - start}


def _snapshot(scene, path: Path, log) -> None:
    import mujoco

    from mjx_tamp.errors import MjxTampError
    from mjx_tamp.render.snapshot import render_frame, write_png

    model = scene.model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("init").id)
    mujoco.mj_forward(model, data)
    try:
        log(f"      snapshot {write_png(render_frame(model, data), path)}")
    except (MjxTampError, RuntimeError, mujoco.FatalError) as err:  # no OpenGL: the pipeline does not need it
        log(f"      (no snapshot: {err})")
