"""Shared fixtures: a small synthetic dataset."""

from __future__ import annotations

import pytest

from learners import write_synthetic


@pytest.fixture(scope="session")
def toy_path(tmp_path_factory) -> str:
    """30 synthetic push demos (~2.5k transitions), 27 train / 3 valid."""
    path = tmp_path_factory.mktemp("data") / "toy.h5"
    write_synthetic(str(path), demos=30, seed=0)
    return str(path)
