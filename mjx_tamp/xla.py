"""XLA settings the project needs before JAX starts its CPU backend."""

from __future__ import annotations

import importlib.metadata
import os

# MJX inside scan/vmap on XLA:CPU (jax 0.10) runs about 1000x slower, and compiles about 3x slower,
# with XLA's CPU fusion emitters (BENCHMARKS.md). The flag touches only the CPU backend. jaxlib 0.11
# no longer knows it and aborts at start-up on an unknown flag, so it is set only for older jaxlibs.
CPU_FLAG = "--xla_cpu_use_fusion_emitters=false"
LAST_JAXLIB_WITH_FLAG = (0, 10)


def cpu_flag_known() -> bool:
    """Whether the installed jaxlib accepts CPU_FLAG."""
    try:
        version = importlib.metadata.version("jaxlib")
    except importlib.metadata.PackageNotFoundError:
        return False
    major_minor = tuple(int(part) for part in version.split(".")[:2] if part.isdigit())
    return major_minor <= LAST_JAXLIB_WITH_FLAG


def configure_cpu(extra_flags: tuple[str, ...] = ()) -> None:
    """Turn the CPU fusion emitters off where jaxlib knows the flag, and add `extra_flags`
    (call before JAX's first computation)."""
    flags = os.environ.get("XLA_FLAGS", "").split()
    wanted = ((CPU_FLAG,) if cpu_flag_known() else ()) + tuple(extra_flags)
    os.environ["XLA_FLAGS"] = " ".join(flags + [f for f in wanted if f not in flags])
