"""A problem's outcome depends on its seed alone: not on the interpreter's hash seed, and a worker's
memory does not grow with the problems it has done; a push whose block fell off the table is no demo."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _python(code: str, hash_seed: int = 0) -> str:
    env = os.environ | {"PYTHONHASHSEED": str(hash_seed)}
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True,
                          check=True, timeout=300).stdout.strip()


def test_a_problems_push_does_not_depend_on_the_hash_seed():
    # problem 12 of seed 0 gave three different pushes under three hash seeds when facts were sets
    code = ("import hashlib; from mjx_tamp.collect.problem import prepare; s = prepare(1, 0, 12, 30.0).start; "
            "print(hashlib.md5(s.qpos.tobytes() + s.ctrl.tobytes() + s.actions.tobytes()).hexdigest())")
    assert _python(code, hash_seed=1) == _python(code, hash_seed=2)


def test_worker_memory_does_not_grow_with_the_problems_it_solves():
    code = ("from mjx_tamp.collect.memory import resident_mb; from mjx_tamp.collect.problem import prepare; "
            "from mjx_tamp.collect.push import part_fields, run_push_mujoco\n"
            "for k in range(12):\n"
            "    p = prepare(1, 0, k, 30.0)\n"
            "    if p.start is not None: part_fields(p.scene, p.start, run_push_mujoco(p.scene, p.start))\n"
            "    print(resident_mb())")
    rss_mb = [float(line) for line in _python(code).split()]
    assert len(rss_mb) == 12
    assert max(rss_mb[3:]) - rss_mb[2] < 20.0, rss_mb


def test_a_push_whose_block_fell_off_the_table_is_not_a_demo():
    # An earlier push of a plan can send the block off the table; the final push then starts from a
    # block falling for ever (the scene has no floor for blocks). Which problems do that depends on the
    # CPU's floating point, so the block is put beyond the table's edge here.
    import dataclasses

    from mjx_tamp.collect.problem import prepare
    from mjx_tamp.collect.push import part_fields, run_push_mujoco

    p = prepare(1, 0, 8, 30.0)
    adr = p.scene.model().joint(f"{p.start.obj}_joint").qposadr[0]
    qpos = p.start.qpos.copy()
    qpos[adr] = p.scene.table.center_xy[0] + p.scene.table.size_xy[0]  # x [m]: past the far edge
    start = dataclasses.replace(p.start, qpos=qpos)
    record = run_push_mujoco(p.scene, start)
    assert not p.scene.table.supports(record.p_world_final)
    fields = part_fields(p.scene, start, record)
    assert fields["status"] == "off_table" and not fields["scripted_success"]
    assert not any(key.startswith("ep_") for key in fields)
