import json

from mjx_tamp.cli import main


def test_plan_json_solved(capsys):
    assert main(["plan", "--objects", "1", "--seed", "11", "--budget", "20", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["solved"] and record["skills"] == ["move_base", "align", "push"] and record["solve_time_s"] < 21


def test_plan_not_solved_exits_3(capsys):
    assert main(["plan", "--objects", "1", "--seed", "1", "--budget", "0.05", "--json"]) == 3
    record = json.loads(capsys.readouterr().out)
    assert not record["solved"] and "budget" in record["reason"]


def test_plan_rejects_impossible_scenes(capsys):
    assert main(["plan", "--objects", "9", "--json"]) == 2


def test_plan_executes_with_replanning(capsys):
    assert main(["plan", "--objects", "1", "--seed", "11", "--budget", "20", "--execute", "--replans", "2", "--json"]) == 0
    execution = json.loads(capsys.readouterr().out)["execution"]
    assert 0 <= execution["replans"] <= 2 and len(execution["pushes"]) >= 1
