"""XLA settings the project needs before JAX starts its CPU backend."""

from __future__ import annotations

import importlib.metadata
import os

# MJX inside scan/vmap on XLA:CPU (jax 0.10) runs about 1000x slower, and compiles about 3x slower,
# with XLA's CPU fusion emitters (BENCHMARKS.md). And with the concurrency-optimized scheduler, MJX
# evaluation programs of a few dozen episodes deadlock at times on a 2-core machine (every runtime thread
# waiting; BENCHMARKS.md, known problems). The flags touch only the CPU backend. jaxlib 0.11 no longer
# knows the first and aborts at start-up on an unknown flag, so they are set only for older jaxlibs.
CPU_FLAGS = ("--xla_cpu_use_fusion_emitters=false", "--xla_cpu_enable_concurrency_optimized_scheduler=false")
LAST_JAXLIB_WITH_FLAGS = (0, 10)


def cpu_flags_known() -> bool:
    """Whether the installed jaxlib accepts CPU_FLAGS."""
    try:
        version = importlib.metadata.version("jaxlib")
    except importlib.metadata.PackageNotFoundError:
        return False
    major_minor = tuple(int(part) for part in version.split(".")[:2] if part.isdigit())
    return major_minor <= LAST_JAXLIB_WITH_FLAGS


def configure_cpu(extra_flags: tuple[str, ...] = ()) -> None:
    """Turn the CPU fusion emitters and the concurrency-optimized scheduler off where jaxlib knows the
    flags, and add `extra_flags` (call before JAX's first computation)."""
    flags = os.environ.get("XLA_FLAGS", "").split()
    wanted = (CPU_FLAGS if cpu_flags_known() else ()) + tuple(extra_flags)
    os.environ["XLA_FLAGS"] = " ".join(flags + [f for f in wanted if f not in flags])
