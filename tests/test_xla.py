import importlib.metadata
import os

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
