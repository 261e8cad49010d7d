"""Suite-wide settings.

MJX inside scan/vmap on XLA:CPU (jax 0.10) runs about 1000x slower and compiles about 3x slower with
XLA's CPU fusion emitters; turn them off before JAX creates its CPU backend.
"""

import os

_FLAG = "--xla_cpu_use_fusion_emitters=false"
if _FLAG not in os.environ.get("XLA_FLAGS", ""):
    os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " " + _FLAG).strip()
