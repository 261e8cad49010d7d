"""XLA settings the project needs before JAX starts its CPU backend."""

from __future__ import annotations

import os

# MJX inside scan/vmap on XLA:CPU (jax 0.10) runs about 1000x slower, and compiles about 3x slower,
# with XLA's CPU fusion emitters (BENCHMARKS.md). The flag touches only the CPU backend.
CPU_FLAG = "--xla_cpu_use_fusion_emitters=false"


def configure_cpu() -> None:
    """Turn the CPU fusion emitters off (call before JAX's first computation)."""
    if CPU_FLAG not in os.environ.get("XLA_FLAGS", ""):
        os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " " + CPU_FLAG).strip()
