"""A workspace carried to another machine with its data and instances trains and evaluates there without
the TAMP stack (OMPL, mink and the `planners` package): only making data or instances needs it."""

import subprocess
import sys
import textwrap


def test_a_workspace_holding_its_inputs_needs_no_tamp_stack(tmp_path):
    for sub, name in (("data", "demos_5.hdf5"), ("data", "demos_5.json"), ("instances", "eval_1obj.npz")):
        (tmp_path / sub).mkdir(exist_ok=True)
        (tmp_path / sub / name).write_text("{\"transitions\": 7}" if name.endswith(".json") else "")
    script = textwrap.dedent(f"""
        import sys
        for name in ("ompl", "mink", "planners"):
            sys.modules[name] = None  # any import of them now fails
        from experiments.scales import SMOKE
        from experiments.stages import Workspace
        import learners, mjx_tamp.evaluate.run  # training and MJX evaluation
        ws = Workspace({str(tmp_path)!r}, SMOKE, progress=False, runs=[])
        print(ws.demos(5).name, ws.demo_stats(5)["transitions"], ws.instances(1).name)
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-1].split() == ["demos_5.hdf5", "7", "eval_1obj.npz"]  # after MJX's notices

    blocked = script.replace("ws.demos(5).name", "ws.demos(6).name")  # not in the folder: must be collected
    done = subprocess.run([sys.executable, "-c", blocked], capture_output=True, text=True, timeout=300)
    assert done.returncode != 0 and "ModuleNotFoundError" in done.stderr
