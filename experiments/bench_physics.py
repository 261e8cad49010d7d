"""Physics throughput of the push scene: MuJoCo C on one core and MJX at large batch.

    python -m experiments.bench_physics                 # GPU sizes: batch 1k, 4k, 16k
    python -m experiments.bench_physics --tiny          # CPU smoke run: batch 2
    python -m experiments.bench_physics --solver-iterations 4 8 20   # the same sizes at each count

Every env starts from the reference push start (gripper beside the block) with a per-env random
perturbation of the push action, so contacts are active throughout. A control step is 10 physics
steps; figures count physics steps. Prints a Markdown table and writes JSON with --out.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import platform
import time

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

from experiments.device_memory import peak_memory_gib
from models import SceneConfig, build_scene
from mjx_tamp.env.mjx_env import MjxPushEnv
from mjx_tamp.env.reference import push_actions, reference_instance

SCENE = SceneConfig(n_objects=1, init_xy_m=((-0.3, 0.05),), random_yaw=False)


def bench_mujoco_c(scene, instance, actions) -> dict:
    from mjx_tamp.env import PushEnv

    env = PushEnv(scene)
    env.reset(instance)
    start = time.perf_counter()
    for a in actions:
        env.step(a)
    seconds = time.perf_counter() - start
    steps = len(actions) * env.layout.n_substeps
    return {"backend": "mujoco-c", "batch": 1, "physics_steps_per_s": steps / seconds, "seconds": seconds}


def solver_iterations_used(scene, instance, actions, rollouts: int = 20, seed: int = 0) -> dict:
    """Newton iterations MuJoCo C takes per physics step to reach the model's tolerance, over `rollouts`
    pushes (the first as given, the rest with N(0, 0.2) action noise), stepped one physics step at a time
    with the iteration cap raised to 100."""
    from mjx_tamp.env import PushEnv, task

    scene = build_scene(dataclasses.replace(scene.config, solver_iterations=100))
    rng = np.random.default_rng(seed)
    used = []
    for i in range(rollouts):
        env = PushEnv(scene)
        env.reset(instance)
        lay, m, d = env.layout, env.model, env.data
        noisy = np.clip(actions + (0.2 * rng.standard_normal(actions.shape) if i else 0.0), -1.0, 1.0)
        for a in noisy:
            d.ctrl[lay.ctrl_arm] = task.arm_targets(np, d.ctrl[lay.ctrl_arm], a, lay.ctrl_arm_low, lay.ctrl_arm_high)
            for _ in range(lay.n_substeps):
                mujoco.mj_step(m, d)
                used.append(int(d.solver_niter[0]))
    used = np.asarray(used)
    return {"physics_steps": len(used), "tolerance": float(m.opt.tolerance), "max": int(used.max()),
            "percentiles_50_90_99_99.9": np.percentile(used, [50, 90, 99, 99.9]).tolist(),
            "fraction_over": {n: float((used > n).mean()) for n in (4, 8, 10)}}


def bench_mjx(env: MjxPushEnv, instance, actions, batch: int, seed: int = 0) -> dict:
    key = jax.random.PRNGKey(seed)
    noise = 0.2 * jax.random.normal(key, (len(actions), batch, actions.shape[1]))
    batch_actions = jnp.clip(jnp.asarray(actions)[:, None, :] + noise, -1.0, 1.0)
    instances = jax.tree_util.tree_map(lambda x: jnp.broadcast_to(jnp.asarray(x), (batch,) + np.shape(x)), instance)

    @jax.jit
    def rollout(instances, batch_actions):
        states = jax.vmap(env.reset)(instances)

        def body(states, a):
            states = jax.vmap(env.step)(states, a)
            return states, states.task.failed

        states, failed = jax.lax.scan(body, states, batch_actions)
        return states.task.obs, failed.any(axis=0)

    start = time.perf_counter()
    compiled = rollout.lower(instances, batch_actions).compile()
    compile_s = time.perf_counter() - start
    jax.block_until_ready(compiled(instances, batch_actions))  # warm-up
    start = time.perf_counter()
    obs, failed = jax.block_until_ready(compiled(instances, batch_actions))
    seconds = time.perf_counter() - start
    steps = batch * len(actions) * env.layout.n_substeps
    record = {
        "backend": f"mjx-{jax.default_backend()}",
        "batch": batch,
        "physics_steps_per_s": steps / seconds,
        "seconds": seconds,
        "compile_s": compile_s,
        "failed_envs": int(np.asarray(failed).sum()),
        "finite": bool(np.all(np.isfinite(np.asarray(obs)))),
    }
    if (peak_gib := peak_memory_gib()) is not None:
        record["peak_gpu_memory_gib"] = peak_gib
    return record


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tiny", action="store_true", help="CPU smoke size")
    parser.add_argument("--batches", type=int, nargs="*", default=[1024, 4096, 16384])
    parser.add_argument("--control-steps", type=int, default=20)
    parser.add_argument("--solver-iterations", type=int, nargs="*", default=[None],
                        help="Newton iterations per physics step, one measurement each (default: the model's)")
    parser.add_argument("--out", help="write the records as JSON here")
    args = parser.parse_args(argv)
    batches, n_ctrl = ([2], 2) if args.tiny else (args.batches, args.control_steps)
    if any(n is not None and n < 1 for n in args.solver_iterations):
        parser.error(f"--solver-iterations takes counts >= 1, got {args.solver_iterations}")
    base_scene = build_scene(SCENE)
    base_instance = reference_instance(base_scene)
    used = solver_iterations_used(base_scene, base_instance,
                                  push_actions(base_scene, base_instance, 100, speed_m_per_step=0.003),
                                  rollouts=2 if args.tiny else 20)
    print("MuJoCo C, Newton iterations to converge:", json.dumps(used), flush=True)
    records = []
    for iterations in args.solver_iterations:
        scene = build_scene(dataclasses.replace(SCENE, solver_iterations=iterations))
        instance = reference_instance(scene)
        actions = push_actions(scene, instance, n_ctrl, speed_m_per_step=0.003)
        tag = {"solver_iterations": int(scene.model().opt.iterations)}
        records.append(bench_mujoco_c(scene, instance, push_actions(scene, instance, 100, speed_m_per_step=0.003)) | tag)
        env = MjxPushEnv(scene)
        for batch in batches:
            records.append(bench_mjx(env, instance, actions, batch) | tag)
            print(json.dumps(records[-1]), flush=True)

    device = jax.devices()[0].device_kind if jax.default_backend() == "gpu" else platform.processor() or "cpu"
    print(f"\ndevice: {device}; model: nq={scene.model().nq} nv={scene.model().nv} pairs={scene.model().npair}; "
          f"{n_ctrl} control steps x 10 physics steps per rollout")
    print("| backend | solver iterations | batch | physics steps/s | compile s | peak GPU GiB |")
    print("|---|---|---|---|---|---|")
    for r in records:
        print(f"| {r['backend']} | {r['solver_iterations']} | {r['batch']} | {r['physics_steps_per_s']:,.0f} | {r.get('compile_s', float('nan')):.1f} "
              f"| {r.get('peak_gpu_memory_gib', float('nan')):.2f} |")
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"device": device, "mujoco_c_iterations_used": used, "records": records}, f, indent=1)


if __name__ == "__main__":
    main()
