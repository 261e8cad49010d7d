"""The accelerator's peak memory, for the benchmarks' records."""

from __future__ import annotations

import jax


def peak_memory_gib() -> float | None:
    """Peak memory in use on the first device since JAX started [GiB]; None where the backend keeps no
    such statistic (XLA:CPU)."""
    stats = jax.devices()[0].memory_stats() or {}
    peak = stats.get("peak_bytes_in_use")
    return None if peak is None else peak / 2**30
