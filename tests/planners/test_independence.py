import subprocess
import sys


def test_planners_import_nothing_from_learners():
    code = "import sys, planners, planners.tiago.executor; print(sorted(m for m in sys.modules if m.split('.')[0] == 'learners'))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
