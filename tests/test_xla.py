import importlib.metadata
import os
import subprocess
import sys

import pytest

from mjx_tamp import xla


@pytest.mark.parametrize("version, known", [("0.10.2", True), ("0.9.0", True), ("0.11.2", False), ("1.0.0", False)])
def test_cpu_flags_only_for_jaxlibs_that_know_them(monkeypatch, version, known):
    monkeypatch.setattr(importlib.metadata, "version", lambda name: version)
    monkeypatch.setenv("XLA_FLAGS", "--xla_gpu_triton_gemm_any=true")
    xla.configure_cpu(("--xla_force_host_platform_device_count=4",))
    flags = set(os.environ["XLA_FLAGS"].split())
    assert all((flag in flags) is known for flag in xla.CPU_FLAGS)
    assert {"--xla_gpu_triton_gemm_any=true", "--xla_force_host_platform_device_count=4"} <= flags


def test_importing_mjx_tamp_sets_the_cpu_flags():
    """Scripts and notebooks that import the package, not only the CLI, get the flags; a user's stay."""
    env = {**os.environ, "XLA_FLAGS": "--xla_gpu_triton_gemm_any=true"}
    out = subprocess.run([sys.executable, "-c", "import os, mjx_tamp; print(os.environ['XLA_FLAGS'])"], env=env,
                         capture_output=True, text=True, check=True).stdout
    flags = set(out.split())
    assert "--xla_gpu_triton_gemm_any=true" in flags
    assert all((flag in flags) is xla.cpu_flags_known() for flag in xla.CPU_FLAGS)
