"""The experiments end to end at the smoke scale (CPU, minutes), the README's quickstart, resumption."""

from __future__ import annotations

import csv
import json
import shutil

import numpy as np
import pytest

from mjx_tamp.cli import main

pytestmark = pytest.mark.slow


def _rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    from experiments.scales import SMOKE

    out = tmp_path_factory.mktemp("smoke")
    assert main(["experiment", "all", "--scale", "smoke", "--out", str(out), "--no-progress"]) == 0
    return out, SMOKE


def test_experiment_1_has_every_checkpoint_of_every_seed(smoke):
    out, s = smoke
    rows = _rows(out / "exp1" / "success.csv")
    checkpoints = s.epochs // s.checkpoint_every
    assert len(rows) == 2 * len(s.demo_sizes) * checkpoints * s.seeds
    assert all(0.0 <= float(r["success_rate"]) <= 1.0 for r in rows)
    results = json.loads((out / "exp1" / "results.json").read_text())
    assert set(results["configs"]) == {f"{a}{n}" for a in ("IL", "ORL") for n in s.demo_sizes}
    assert all(results["transitions"][str(n)] > n for n in s.demo_sizes)  # several steps per demo
    assert (out / "exp1" / "success_vs_epoch.png").stat().st_size > 10_000


def test_experiment_2_compares_tqc_checkpoints_with_offline_policies(smoke):
    out, s = smoke
    results = json.loads((out / "exp2" / "results.json").read_text())
    tqc = results["tqc"]
    assert len(tqc["interactions"]) == s.tqc_episodes // s.tqc_checkpoint_every
    assert set(tqc["contacts"]) >= {"arm_table_episodes", "arm_pushed_episodes"}
    assert all(len(v) == s.tqc_seeds for v in tqc["contacts"].values())
    assert len(results["offline"]) == len(s.demo_sizes)


def test_experiment_3_table_covers_every_object_count_and_skill(smoke):
    out, s = smoke
    rows = _rows(out / "exp3" / "table.csv")
    assert {(int(r["objects"]), r["policy"]) for r in rows} == {
        (k, p) for k in s.objects for p in ("scripted", f"IL{s.exp3_demos}", f"ORL{s.exp3_demos}")}
    for k in s.objects:
        records = [json.loads(line) for line in (out / "exp3" / f"whole_task_{k}obj.jsonl").read_text().splitlines()]
        assert sorted(r["problem"] for r in records) == list(range(s.whole_task_problems))
        runs = [x for r in records if r["solved"] for x in r["skills"].values()]
        assert all(0 <= x["replanning"]["replans"] <= s.whole_task_replans and isinstance(x["replanning"]["replan_error"], str)
                   for x in runs)  # and closed loop, with why a replan failed ("" if none did)
        assert all(isinstance(y["pushes_tipped"], int) and y["pushes_tipped"] >= 0
                   for x in runs for y in (x, x["replanning"]))  # tipped blocks counted, open and closed loop
        with np.load(out / "eval" / f"scripted__eval_{k}obj.npz") as f:  # a rate over instances, not their median
            scripted_rate = float(f["success"].mean())
        row = next(r for r in rows if int(r["objects"]) == k and r["policy"] == "scripted")
        assert float(row["push_median"]) == pytest.approx(scripted_rate)
    report = (out / "REPORT.md").read_text()
    assert "Experiment 1" in report and "Table I" in report and "not the paper's scale" in report
    assert report.count("misaligned starts") == len(s.objects)  # each instance set's filter, beside Table I


def test_a_finished_experiment_is_not_redone(smoke):
    out, _ = smoke
    stamps = {p: p.stat().st_mtime_ns for p in (out / "eval").glob("*.npz")}
    stamps |= {p: p.stat().st_mtime_ns for p in (out / "data").glob("*.hdf5")}
    assert main(["experiment", "exp1", "exp3", "--scale", "smoke", "--out", str(out), "--no-progress"]) == 0
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps


def test_a_killed_evaluation_keeps_its_finished_calls_and_resumes_with_the_rest(smoke, tmp_path, monkeypatch):
    import experiments.stages as stages
    import mjx_tamp.evaluate.run as run

    out, s = smoke
    copy = tmp_path / "killed"
    shutil.copytree(out, copy)
    name = f"bcq_{s.demo_sizes[0]}__eval_1obj"
    with np.load(out / "eval" / f"{name}.npz") as full:
        full = dict(full)
    (copy / "eval" / f"{name}.npz").unlink()
    monkeypatch.setattr(run, "TARGET_ENVS", s.seeds * s.instances)  # one checkpoint per program call
    store = stages.Workspace._store_part

    def store_then_die(self, name, part):
        store(self, name, part)
        raise KeyboardInterrupt

    monkeypatch.setattr(stages.Workspace, "_store_part", store_then_die)
    ws = stages.Workspace(copy, s, progress=False)
    run_dir, instances = copy / "runs" / f"bcq_{s.demo_sizes[0]}", copy / "instances" / "eval_1obj.npz"
    with pytest.raises(KeyboardInterrupt):
        ws.evaluation(run_dir, instances)
    first, *rest = [int(e) for e in full["epochs"]]
    kept = ws._cached(name)
    assert kept.epochs == [first]
    monkeypatch.setattr(stages.Workspace, "_store_part", store)
    asked, evaluate = [], run.evaluate_run

    def recorded(*args, epochs, **kwargs):
        asked.append(epochs)
        return evaluate(*args, epochs=epochs, **kwargs)

    monkeypatch.setattr(run, "evaluate_run", recorded)
    resumed = ws.evaluation(run_dir, instances)
    assert asked == [rest]
    assert resumed.epochs == [first, *rest] and resumed.success.shape == full["success"].shape
    np.testing.assert_array_equal(resumed.final_distance_m[0], kept.final_distance_m[0])  # kept through the merge


@pytest.mark.parametrize("config", ["ORL", "TQC"])
def test_a_follower_evaluates_each_checkpoint_as_training_writes_it(smoke, tmp_path, monkeypatch, config):
    import experiments.stages as stages
    import mjx_tamp.evaluate.run as run

    out, s = smoke
    copy = tmp_path / "training"
    shutil.copytree(out, copy)
    n = s.demo_sizes[0]
    name, run_name, seeds = {"ORL": (f"ORL{n}", f"bcq_{n}", s.seeds), "TQC": ("TQC", "tqc", s.tqc_seeds)}[config]
    (copy / "eval" / f"{run_name}__eval_1obj.npz").unlink()
    checkpoints, unwritten = copy / "runs" / run_name / "checkpoints", tmp_path / "unwritten"
    epochs = sorted(int(p.name) for p in checkpoints.iterdir() if p.name.isdigit())
    unwritten.mkdir()
    for e in epochs:  # training has not started
        (checkpoints / str(e)).rename(unwritten / str(e))

    def train_until_next_checkpoint(poll_s):
        e = next(e for e in epochs if not (checkpoints / str(e)).exists())
        (unwritten / str(e)).rename(checkpoints / str(e))

    asked, evaluate = [], run.evaluate_run

    def recorded(*args, epochs, **kwargs):
        asked.append(list(epochs))
        return evaluate(*args, epochs=epochs, **kwargs)

    monkeypatch.setattr(run, "evaluate_run", recorded)
    ws = stages.Workspace(copy, s, progress=False, runs=[])
    evaluation = ws.follow([name], group=1, wait=train_until_next_checkpoint)[name]
    assert len(epochs) >= 2 and asked == [[e] for e in epochs]  # each checkpoint once, as soon as it was written
    assert evaluation.epochs == epochs and evaluation.success.shape == (len(epochs), seeds, s.instances)
    assert ws.evaluation(copy / "runs" / run_name, copy / "instances" / "eval_1obj.npz").epochs == epochs
    assert len(asked) == len(epochs)  # the training call finds them evaluated


def test_following_refuses_what_it_cannot_follow(smoke, capsys):
    out, _ = smoke
    assert main(["experiment", "exp1", "--scale", "smoke", "--follow", "SAC", "--out", str(out)]) == 2
    assert "cannot follow SAC" in capsys.readouterr().err
    assert main(["experiment", "exp1", "--scale", "smoke", "--follow", "IL6", "--runs", "IL6", "--out", str(out)]) == 2
    assert "leave out --runs" in capsys.readouterr().err


def test_results_assemble_from_evaluations_without_checkpoints(smoke, tmp_path):
    out, s = smoke
    copy = tmp_path / "brought_back"
    shutil.copytree(out, copy, ignore=shutil.ignore_patterns("checkpoints", "resume", "collect", "*.hdf5", ".jax_cache"))
    (copy / "eval" / f"bcq_{s.demo_sizes[-1]}__eval_1obj.npz").unlink()
    assert main(["experiment", "exp1", "exp2", "exp3", "--scale", "smoke", "--runs", "none", "--out", str(copy),
                 "--no-progress"]) == 0
    full, part = (json.loads((d / "exp1" / "results.json").read_text()) for d in (out, copy))
    missing = f"ORL{s.demo_sizes[-1]}"
    assert part["missing"] == [missing] and full["missing"] == []
    assert part["configs"] == {name: c for name, c in full["configs"].items() if name != missing}
    full, part = (json.loads((d / "exp2" / "results.json").read_text()) for d in (out, copy))
    assert part["tqc"] == full["tqc"] and part["missing"] == [missing]
    assert _rows(copy / "exp3" / "table.csv") == _rows(out / "exp3" / "table.csv")  # exp3_demos is not the missing size
    assert not (copy / "data" / f"demos_{s.demo_sizes[0]}.hdf5").exists()  # nothing was collected again
    assert f"left out): {missing}" in (copy / "REPORT.md").read_text()


def test_unknown_run_names_are_refused(smoke, capsys):
    out, _ = smoke
    assert main(["experiment", "exp1", "--scale", "smoke", "--runs", "IL7", "--out", str(out)]) == 2
    assert "no configuration IL7" in capsys.readouterr().err


def test_a_folder_keeps_its_scale(smoke, capsys):
    out, _ = smoke
    assert main(["experiment", "exp1", "--scale", "smoke", "--set", "seeds=3", "--out", str(out)]) == 2
    assert "other settings" in capsys.readouterr().err


def test_unknown_scale_fields_are_refused(tmp_path, capsys):
    assert main(["experiment", "exp1", "--set", "epoch=3", "--out", str(tmp_path)]) == 2
    assert "no scale field 'epoch'" in capsys.readouterr().err
