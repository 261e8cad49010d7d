"""`mjx-tamp render {scene,plan,rollout}`: images and videos of scenes, executed TAMP plans and policy pushes.

- scene: the scene's initial state as a PNG;
- plan: solve a TAMP problem, run the plan in MuJoCo (base motion, align, push, pick, place), record it;
  the push is the scripted one or a trained policy (`--push RUN_DIR`);
- rollout: a training run's policy (one seed of one checkpoint) or the scripted push from instances of an
  instance file, run in MJX or MuJoCo C, one view or a grid of several; a disk marks each goal (orange,
  blue while the object is within 5 cm of it).
`--out` takes .png (the last frame), .gif or .mp4; `--viewer` plays the motion in MuJoCo's viewer
instead or as well (needs a display). Exit codes: 0 done, 2 bad arguments, 3 plan not solved.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from mjx_tamp.cli.output import add_json_flag, emit
from mjx_tamp.errors import MjxTampError

NOT_SOLVED_EXIT = 3
FRAME_W, FRAME_H = 640, 480  # default video size; a grid's views share it


def register(subparsers) -> None:
    p = subparsers.add_parser("render", help="images and videos of scenes, plans and policy rollouts",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    targets = p.add_subparsers(dest="target", required=True)

    scene = targets.add_parser("scene", help="the initial state of a scene (PNG)")
    _scene_arguments(scene)
    _output_arguments(scene, "overview", video=False)
    scene.set_defaults(func=run_scene)

    plan = targets.add_parser("plan", help="a TAMP plan executed in MuJoCo")
    _scene_arguments(plan)
    from planners import DEFAULT_BUDGET_S

    plan.add_argument("--budget", type=float, default=DEFAULT_BUDGET_S, metavar="SECONDS",
                      help="solver wall-clock budget")
    plan.add_argument("--push", default="scripted", metavar="scripted|RUN_DIR",
                      help="push skill: the scripted push or a trained run (closed loop), as in `mjx-tamp plan`")
    plan.add_argument("--push-epoch", type=int, help="checkpoint of --push RUN_DIR (default: the latest)")
    plan.add_argument("--push-seed-index", type=int, default=0, help="which seed of --push RUN_DIR acts")
    _output_arguments(plan, "wide")
    plan.set_defaults(func=run_plan)

    rollout = targets.add_parser("rollout", help="push episodes of a learned policy or of the scripted push")
    rollout.add_argument("run_dir", nargs="?", help="the --out folder of `mjx-tamp train` (omit with --scripted)")
    rollout.add_argument("--scripted", action="store_true", help="the scripted push stored with the instances")
    rollout.add_argument("--instances", required=True, help="instance file (.npz) from `mjx-tamp instances`")
    rollout.add_argument("--epoch", type=int, help="checkpoint (default: the latest; TQC: episodes)")
    rollout.add_argument("--seed-index", type=int, default=0, help="which of the run's seeds")
    rollout.add_argument("--instance", type=int, default=0, help="first instance shown (index into the file)")
    rollout.add_argument("--grid", type=int, default=1, metavar="N", help="show N instances from --instance on, tiled")
    rollout.add_argument("--horizon", type=int, default=200, help="control steps per episode (20 Hz)")
    rollout.add_argument("--backend", choices=("mjx", "mujoco"),
                         help="where the episodes run (default: mjx on a GPU, mujoco on a CPU)")
    rollout.add_argument("--seed", type=int, default=0, help="seeds the policy's sampling (BCQ)")
    _output_arguments(rollout, "top")
    rollout.set_defaults(func=run_rollout)


def _scene_arguments(p) -> None:
    p.add_argument("--objects", type=int, default=1, help="number of blocks (1-5)")
    p.add_argument("--pushable", type=int, default=1, help="how many of them are not graspable (must be pushed)")
    p.add_argument("--seed", type=int, default=0, help="scene (and stream sampling) seed")


def _output_arguments(p, camera: str, video: bool = True) -> None:
    kinds = "FILE.{png,gif,mp4}" if video else "FILE.png"
    p.add_argument("--out", metavar=kinds, help="write an image" + (" or a video" if video else ""))
    p.add_argument("--viewer", action="store_true", help="open MuJoCo's interactive viewer (needs a display)")
    p.add_argument("--camera", default=camera,
                   help="model camera (overview, head_camera) or one aimed at the table: top, wide (default: %(default)s)")
    p.add_argument("--width", type=int, help=f"width of each view [px] (default {FRAME_W} over a grid's columns)")
    p.add_argument("--height", type=int, help=f"height of each view [px] (default {FRAME_H} over a grid's columns)")
    p.add_argument("--shadows", action=argparse.BooleanOptionalAction,
                   help="draw shadows (default: yes, except in videos on OSMesa, where they cost 10x the time)")
    if video:
        p.add_argument("--fps", type=float, default=10.0, help="video frames per second (default: %(default)s)")
        p.add_argument("--speed", type=float, default=1.0, help="playback speed, × real time (default: %(default)s)")
        p.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    add_json_flag(p)


def run_scene(args) -> int:
    from models import SceneConfig, build_scene
    from mjx_tamp.render.trajectory import Trajectory

    out = _check_request(args, (".png",))
    scene = build_scene(SceneConfig(n_objects=args.objects, n_pushable=args.pushable, seed=args.seed))
    model = scene.model()
    trajectory = Trajectory(model.key("init").qpos[None].copy(), dt_s=model.opt.timestep)
    record = {"n_objects": args.objects, "seed": args.seed} | _show(args, out, model, [trajectory])
    emit(args, record, _describe(record))
    return 0


def run_plan(args) -> int:
    from models import SceneConfig, build_scene
    from planners import build_problem, solve
    from mjx_tamp.render.plan_trace import trace_plan
    from mjx_tamp.skills import SkillLibrary

    out = _check_request(args)
    push = SkillLibrary(push=args.push, epoch=args.push_epoch, seed_index=args.push_seed_index).push_factory()
    scene = build_scene(SceneConfig(n_objects=args.objects, n_pushable=args.pushable, seed=args.seed))
    plan = solve(build_problem(scene), budget_s=args.budget)
    record = {"solved": plan.solved, "solve_time_s": plan.solve_time_s, "skills": plan.skills}
    if not plan.solved:
        emit(args, record | {"reason": plan.reason},
             f"not solved in {plan.solve_time_s:.2f} s: {plan.reason}; nothing rendered")
        return NOT_SOLVED_EXIT
    trajectory, result = trace_plan(scene, plan, push)
    record |= {"push_skill": args.push, "task_success": result.task_success, "control_steps": result.control_steps}
    record |= _show(args, out, scene.model(), [trajectory])
    emit(args, record, f"plan {' → '.join(plan.skills)}: task {'succeeded' if result.task_success else 'failed'}"
                       f" in {result.control_steps} control steps\n" + _describe(record))
    return 0


def run_rollout(args) -> int:
    import jax

    from mjx_tamp.evaluate.instances import load_instances
    from mjx_tamp.render.errors import RenderError
    from mjx_tamp.render.rollout_trace import load_run_policy, scripted, trace_rollouts

    if bool(args.run_dir) == bool(args.scripted):
        raise MjxTampError("give either a run folder or --scripted (not both, not neither)")
    if args.grid < 1:
        raise RenderError(f"--grid {args.grid}: show at least one instance")
    if args.viewer and args.grid > 1:
        raise RenderError("the viewer plays one episode: drop --grid (or write the grid to --out FILE.mp4)")
    out = _check_request(args)
    instances = load_instances(args.instances)
    if args.scripted:
        (policy, params), epoch = scripted(instances), None
    else:
        policy, params, epoch = load_run_policy(args.run_dir, args.epoch, args.seed_index)
    backend = args.backend or ("mujoco" if jax.default_backend() == "cpu" else "mjx")
    indices = list(range(args.instance, args.instance + args.grid))
    key = jax.random.PRNGKey(args.seed)
    trajectories = trace_rollouts(instances, indices, policy, params, key, args.horizon, backend)
    reached = [bool(t.at_goal.any()) for t in trajectories]
    record = {"policy": policy.name, "epoch": epoch, "seed_index": None if args.scripted else args.seed_index,
              "instances": indices, "reached": reached, "backend": backend}
    record |= _show(args, out, instances.scene().model(), trajectories)
    emit(args, record, f"{policy.name}: instances {indices}, goal reached {sum(reached)}/{len(reached)}\n"
                       + _describe(record))
    return 0


def _check_request(args, suffixes: tuple[str, ...] | None = None) -> Path | None:
    """The output path (suffix checked), or None for viewer only; before any solving or simulating."""
    from mjx_tamp.render import video
    from mjx_tamp.render.viewer import require_display

    if not args.out and not args.viewer:
        raise MjxTampError("nothing to show: give --out FILE (an image or a video) and/or --viewer")
    for name in ("width", "height", "fps", "speed"):
        value = getattr(args, name, None)
        if value is not None and value <= 0:
            raise MjxTampError(f"--{name} {value}: give a positive number")
    if args.viewer:
        require_display()
    return video.check_out(args.out, suffixes or video.SUFFIXES) if args.out else None


def _show(args, out: Path | None, model, trajectories) -> dict:
    """Write `out` and/or open the viewer; what was written, for the record."""
    from mjx_tamp.render import grid
    from mjx_tamp.render.frames import FrameRenderer
    from mjx_tamp.render.trajectory import frame_stride, replay
    from mjx_tamp.render.video import write_frames

    record = {}
    if out is not None:
        image = out.suffix.lower() == ".png"
        shown = [t.final() for t in trajectories] if image else trajectories
        columns = grid.grid_columns(len(shown))
        width, height = args.width or FRAME_W // columns, args.height or FRAME_H // columns
        fps = getattr(args, "fps", 1.0)
        stride = frame_stride(shown[0].dt_s, fps, getattr(args, "speed", 1.0))
        shadows = True if args.shadows is None and image else args.shadows  # one frame: shadows are cheap
        with FrameRenderer(model, args.camera, height, width, shadows) as renderer:
            frames = replay(model, shown, renderer, stride, progress=not getattr(args, "no_progress", True))
        path = write_frames(frames, out, fps)
        record |= {"out": str(path), "frames": len(frames), "fps": fps,
                   "frame_size": [int(frames[0].shape[1]), int(frames[0].shape[0])],
                   "duration_s": max(t.duration_s for t in trajectories)}
    if args.viewer:
        from mjx_tamp.render.viewer import play

        play(model, trajectories[0], getattr(args, "speed", 1.0))
        record["viewer"] = True
    return record


def _describe(record: dict) -> str:
    if "out" not in record:
        return "viewer closed"
    return (f"wrote {record['out']}: {record['frames']} frame(s) of {record['frame_size'][0]}x{record['frame_size'][1]}"
            f" at {record['fps']:g} fps, {record['duration_s']:.1f} s of motion")
