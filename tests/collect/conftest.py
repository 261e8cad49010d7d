import pytest

from mjx_tamp.collect.collector import CollectConfig, collect

DEMOS = 3
SEED = 1
BUDGET_S = 20.0


@pytest.fixture(scope="session")
def reference_run(tmp_path_factory):
    """3 demos (problems of collection seed 1) collected on MuJoCo C by one worker."""
    out = tmp_path_factory.mktemp("collect_ref")
    record = collect(out, CollectConfig(demos=DEMOS, seed=SEED, budget_s=BUDGET_S), progress=False)
    return out, record
