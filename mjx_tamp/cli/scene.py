"""`mjx-tamp scene`: build a scene, let it settle, print its summary, optionally write a PNG."""

from __future__ import annotations

import mujoco
import numpy as np

from models import SceneConfig, build_scene
from mjx_tamp.cli.output import add_json_flag, emit
from mjx_tamp.errors import SceneError

SETTLE_S = 1.0  # simulated time the scene is stepped to show it is at rest and finite


def register(subparsers) -> None:
    p = subparsers.add_parser("scene", help="build a TIAGo + table + blocks scene and print its summary")
    p.add_argument("--objects", type=int, default=1, help="number of blocks (1-5)")
    p.add_argument("--pushable", type=int, default=1, help="how many of them are not graspable (must be pushed)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--image", metavar="FILE.png", help="write an overview image")
    p.add_argument("--xml", metavar="FILE.xml", help="write the scene's MJCF")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    scene = build_scene(SceneConfig(n_objects=args.objects, n_pushable=args.pushable, seed=args.seed))
    model = scene.model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("init").id)
    mujoco.mj_step(model, data, nstep=round(SETTLE_S / model.opt.timestep))
    if not np.all(np.isfinite(data.qpos)):
        raise SceneError("the scene diverged while settling: report this scene's seed and size")
    drift = max(float(np.linalg.norm(data.body(o.name).xpos - o.p_world_init)) for o in scene.objects)
    record = scene.summary() | {"settle_s": SETTLE_S, "max_object_drift_m": drift}
    if args.image:
        from mjx_tamp.render.snapshot import render_frame, write_png

        record["image"] = str(write_png(render_frame(model, data), args.image))
    if args.xml:
        with open(args.xml, "w") as f:
            f.write(scene.mjcf)
        record["xml"] = args.xml
    lines = [
        f"scene: {record['n_objects']} objects ({record['n_pushable']} pushable), nq={record['nq']} nv={record['nv']} "
        f"ngeom={record['ngeom']} contact pairs={record['contact_pairs']} timestep={record['timestep_s']} s",
        *(f"  {o.name}: {'graspable' if o.graspable else 'pushable '} at {np.round(o.p_world_init, 3).tolist()} "
          f"goal {np.round(o.p_world_goal, 3).tolist()}" for o in scene.objects),
        f"settled {SETTLE_S} s: objects moved at most {drift * 1000:.1f} mm",
    ]
    if args.image:
        lines.append(f"image: {record['image']}")
    emit(args, record, "\n".join(lines))
    return 0
