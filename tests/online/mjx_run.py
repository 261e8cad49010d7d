"""Two tiny rounds of TQC on MJX through `mjx-tamp train tqc`, then the MJX evaluator on the checkpoint.

`python -m tests.online.mjx_run INSTANCES OUT` prints the train command's JSON line, then one JSON line
with the evaluation's arrays. test_mjx.py runs it in a subprocess so that it can set XLA_FLAGS.
"""

from __future__ import annotations

import json
import sys

import jax
import numpy as np

from learners.tqc_checkpoint import load_tqc_checkpoint
from mjx_tamp.cli import main
from mjx_tamp.env.mjx_env import MjxPushEnv
from mjx_tamp.evaluate.instances import load_instances
from mjx_tamp.evaluate.policies import learned_policy
from mjx_tamp.evaluate.rollout import evaluate_policies, make_evaluator

TINY = {"envs": 2, "horizon": 3, "updates_per_step": 2, "tqc.hidden": "[16]", "tqc.batch_size": 8,
        "her.buffer_size": 60}


def run(instances_path: str, out: str) -> None:
    sets = [a for k, v in TINY.items() for a in ("--set", f"{k}={v}")]
    code = main(["train", "tqc", "--instances", instances_path, "--out", out, "--episodes", "4", "--seeds", "2",
                 "--checkpoint-every", "2", "--json", "--no-progress", *sets])
    if code:
        sys.exit(code)
    instances = load_instances(instances_path)
    restored = load_tqc_checkpoint(out)
    policy = learned_policy(restored.learner)
    evaluate = make_evaluator(MjxPushEnv(instances.scene(), instances.object_index), policy, TINY["horizon"])
    results = evaluate_policies(evaluate, policy, restored.policy_params(), instances, jax.random.PRNGKey(0), chunk=2)
    print(json.dumps({"episodes": restored.epoch, "reached": np.asarray(results.reached).tolist(),
                      "failed": np.asarray(results.failed).tolist(),
                      "final_distance_m": np.asarray(results.final_distance_m).tolist()}))


if __name__ == "__main__":
    run(sys.argv[1], sys.argv[2])
