"""The MJX training round through the CLI: 2 seeds × 2 envs × 3 steps, 2 rounds; the evaluator runs
its checkpoint. In a subprocess with XLA:CPU's fusion emitters off: with them, MJX steps inside loops
run about 1000 times slower on CPU (jax 0.10.2), and compile 3 times slower."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from mjx_tamp.evaluate.instances import reference_instances
from mjx_tamp.online.collisions import KINDS

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parents[2]


def test_mjx_training_counts_contacts_and_its_checkpoint_evaluates(tmp_path):
    path = reference_instances(2, seed=0).save(tmp_path / "instances.npz")
    env = {**os.environ,  # XLA_FLAGS from tests/conftest.py
           "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, "-m", "tests.online.mjx_run", str(path), str(tmp_path / "run")],
                          capture_output=True, text=True, env=env, cwd=ROOT, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    train, evaluation = [json.loads(line) for line in proc.stdout.splitlines() if line.startswith("{")]
    assert train["episodes"] == 4 and train["epochs"] == 2 and train["seeds"] == 2
    assert [c.rsplit("/", 1)[1] for c in train["checkpoints"]] == ["2", "4"]
    assert train["update_to_data"] == 1.0 and train["final_train_loss"] > 0
    for kind in KINDS:
        steps, episodes = train["collisions_per_seed"][f"{kind}_steps"], train["collisions_per_seed"][f"{kind}_episodes"]
        assert all(0 <= e <= 4 and e <= s <= 4 * 3 for s, e in zip(steps, episodes)), (kind, steps, episodes)
    with open(tmp_path / "run" / "metrics.csv") as f:
        rows = list(csv.DictReader(f))
    assert [(r["epoch"], r["seed"]) for r in rows] == [("1", "0"), ("1", "1"), ("2", "0"), ("2", "1")]
    assert all(float(r["failed"]) == 0 for r in rows)
    assert evaluation["episodes"] == 4
    assert len(evaluation["reached"]) == 2 and len(evaluation["reached"][0]) == 2  # [seeds][instances]
    assert not any(any(row) for row in evaluation["failed"])
