"""mjx_tamp: TAMP demonstrations to learned push skills on MuJoCo / MJX."""

from mjx_tamp import gl as _gl
from mjx_tamp.errors import MjxTampError

_gl.select_backend()

__all__ = ["MjxTampError"]
__version__ = "0.1.0"
