"""Suite-wide settings and fixtures.

MJX inside scan/vmap on XLA:CPU (jax 0.10) runs about 1000x slower and compiles about 3x slower with
XLA's CPU fusion emitters; importing mjx_tamp turns them off before JAX creates its CPU backend.
"""

import mjx_tamp  # noqa: F401  (first: sets XLA_FLAGS, inherited by the tests' subprocesses, and the GL backend)

import pytest


@pytest.fixture(scope="session")
def toy_path(tmp_path_factory) -> str:
    """30 synthetic push demos (~2.5k transitions), 27 train / 3 valid (learners and evaluator tests)."""
    from learners import write_synthetic

    path = tmp_path_factory.mktemp("data") / "toy.h5"
    write_synthetic(str(path), demos=30, seed=0)
    return str(path)
