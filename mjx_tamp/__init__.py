"""mjx_tamp: TAMP demonstrations to learned push skills on MuJoCo / MJX.

Importing it picks MuJoCo's headless GL backend (mjx_tamp.gl) and sets the XLA CPU flags MJX needs
(mjx_tamp.xla). Import it before JAX computes anything, or MJX on the CPU runs without them.
"""

from mjx_tamp import gl as _gl
from mjx_tamp import xla as _xla
from mjx_tamp.errors import MjxTampError

_gl.select_backend()
_xla.configure_cpu()

__all__ = ["MjxTampError"]
__version__ = "0.1.0"
