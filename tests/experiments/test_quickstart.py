"""The README's main job runs end to end and writes its plot, table and report."""

import csv
import json

import pytest

from mjx_tamp.cli import main

pytestmark = pytest.mark.slow


def test_quickstart_writes_plot_table_and_report(tmp_path, capsys):
    assert main(["quickstart", "--out", str(tmp_path / "qs"), "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["plan_skills"][-1] == "push"
    with open(record["table"], newline="") as f:
        configs = {row["config"] for row in csv.DictReader(f)}
    assert configs == {"IL40", "ORL40"}
    exp1 = record["exp1"]
    assert 0.0 <= exp1["scripted_push_success"] <= 1.0 and exp1["transitions"]["40"] > 40 * 20
    assert "Experiment 1" in open(record["report"]).read()
