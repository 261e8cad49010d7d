"""Suite-wide settings and fixtures.

MJX inside scan/vmap on XLA:CPU (jax 0.10) runs about 1000x slower and compiles about 3x slower with
XLA's CPU fusion emitters; turn them off before JAX creates its CPU backend.
"""

import os

_FLAG = "--xla_cpu_use_fusion_emitters=false"
if _FLAG not in os.environ.get("XLA_FLAGS", ""):
    os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " " + _FLAG).strip()


import pytest  # noqa: E402  (after the flag: JAX must not start first)

import mjx_tamp  # noqa: E402,F401  (selects MuJoCo's headless GL backend before anything imports mujoco)


@pytest.fixture(scope="session")
def toy_path(tmp_path_factory) -> str:
    """30 synthetic push demos (~2.5k transitions), 27 train / 3 valid (learners and evaluator tests)."""
    from learners import write_synthetic

    path = tmp_path_factory.mktemp("data") / "toy.h5"
    write_synthetic(str(path), demos=30, seed=0)
    return str(path)
