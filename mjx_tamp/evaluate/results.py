"""Evaluation results as files: one CSV row per episode, one JSON summary, a success-vs-checkpoint PNG.

`success` is the paper's push success (the object came within 5 cm of the goal within the horizon:
robomimic's terminate-on-success rollouts); `final_success` asks the same of the last step.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from mjx_tamp.errors import MjxTampError
from mjx_tamp.evaluate.rollout import EpisodeResults


@dataclass(frozen=True)
class Evaluation:
    """Results of C checkpoints × S seeds × N instances (arrays shaped [C, S, N])."""

    policy: str
    epochs: list[int]  # one per checkpoint (0 for the scripted push)
    success: np.ndarray
    final_success: np.ndarray
    final_distance_m: np.ndarray
    steps: np.ndarray
    failed: np.ndarray

    @classmethod
    def from_episodes(cls, policy: str, epochs: list[int], seeds: int, episodes: EpisodeResults) -> "Evaluation":
        def shaped(x):
            return np.asarray(x).reshape(len(epochs), seeds, -1)

        return cls(policy, list(epochs), shaped(episodes.reached), shaped(episodes.final_success),
                   shaped(episodes.final_distance_m), shaped(episodes.steps), shaped(episodes.failed))

    def merged(self, other: "Evaluation") -> "Evaluation":
        """This evaluation and `other`'s checkpoints of the same policy, seeds and instances, in epoch order
        (`other` wins where both hold a checkpoint)."""
        if other.policy != self.policy or other.success.shape[1:] != self.success.shape[1:]:
            raise MjxTampError(f"cannot merge an evaluation of {other.policy} {other.success.shape[1:]} (seeds, "
                               f"instances) into one of {self.policy} {self.success.shape[1:]}")
        mine = [c for c, e in enumerate(self.epochs) if e not in other.epochs]
        epochs = [self.epochs[c] for c in mine] + list(other.epochs)
        order = np.argsort(epochs, kind="stable")

        def joined(name):
            return np.concatenate([getattr(self, name)[mine], getattr(other, name)])[order]

        return Evaluation(self.policy, [epochs[i] for i in order], **{f: joined(f) for f in RESULT_FIELDS})

    def summary(self) -> dict:
        return {
            "policy": self.policy,
            "epochs": self.epochs,
            "success": self.success.astype(int).tolist(),
            "success_rate": float(self.success.mean()),
            "success_rate_per_checkpoint": self.success.mean(axis=(1, 2)).tolist(),
            "final_success_rate": float(self.final_success.mean()),
            "median_final_distance_m": float(np.median(self.final_distance_m)),
            "physics_failures": int(self.failed.sum()),
            "episodes": int(self.success.size),
        }

    def write(self, out_dir: str | Path) -> tuple[Path, Path]:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        csv_path, json_path = out / f"{self.policy}_episodes.csv", out / f"{self.policy}_summary.json"
        with open(csv_path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["epoch", "seed", "instance", "success", "final_success", "final_distance_m", "steps", "physics_failure"])
            for (c, s, i), ok in np.ndenumerate(self.success):
                w.writerow([self.epochs[c], s, i, int(ok), int(self.final_success[c, s, i]),
                            f"{self.final_distance_m[c, s, i]:.5f}", int(self.steps[c, s, i]), int(self.failed[c, s, i])])
        json_path.write_text(json.dumps(self.summary()))
        return csv_path, json_path

    def plot(self, out_dir: str | Path) -> Path:
        """<policy>_success.png: success rates vs checkpoint, median over seeds with the range as a band."""
        from learners.curves import plot_seed_curves

        rates = {"success": self.success.mean(axis=2), "final success": self.final_success.mean(axis=2)}  # [C, S]
        return plot_seed_curves(Path(out_dir) / f"{self.policy}_success.png", np.asarray(self.epochs),
                                {"success rate": rates},
                                xlabel="checkpoint (epoch; TQC: episodes per seed)",
                                title=f"{self.policy} on {self.success.shape[2]} instances")


# The per-episode arrays of an Evaluation, as stored in files.
RESULT_FIELDS = tuple(f.name for f in fields(Evaluation) if f.name not in ("policy", "epochs"))
