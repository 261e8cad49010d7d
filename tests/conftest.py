"""Suite-wide settings and fixtures.

MJX inside scan/vmap on XLA:CPU (jax 0.10) runs about 1000x slower and compiles about 3x slower with
XLA's CPU fusion emitters; turn them off before JAX creates its CPU backend.
"""

from mjx_tamp.xla import configure_cpu

configure_cpu()  # before JAX starts; subprocesses of tests inherit XLA_FLAGS

import pytest  # noqa: E402  (after the flag: JAX must not start first)

import mjx_tamp  # noqa: E402,F401  (selects MuJoCo's headless GL backend before anything imports mujoco)


@pytest.fixture(scope="session")
def toy_path(tmp_path_factory) -> str:
    """30 synthetic push demos (~2.5k transitions), 27 train / 3 valid (learners and evaluator tests)."""
    from learners import write_synthetic

    path = tmp_path_factory.mktemp("data") / "toy.h5"
    write_synthetic(str(path), demos=30, seed=0)
    return str(path)
