"""Pick a headless OpenGL backend for MuJoCo's renderer before mujoco is imported.

MuJoCo reads MUJOCO_GL once, at import. When it is unset and there is no display, use EGL where NVIDIA's
EGL driver and the EGL loader (libEGL) are installed (GPU machines) and OSMesa where libOSMesa is (CPU machines: Debian's
`libosmesa6`); otherwise leave it unset, so that importing mujoco never fails for want of a GL
library (only rendering does, with INSTALL_HINT). A user's own MUJOCO_GL always wins.
"""

from __future__ import annotations

import ctypes.util
import os

INSTALL_HINT = (
    "no headless OpenGL found: install OSMesa (Debian/Ubuntu: apt-get install libosmesa6) "
    "or run on a machine with EGL, or set MUJOCO_GL yourself"
)


def select_backend() -> str | None:
    if "MUJOCO_GL" in os.environ or os.environ.get("DISPLAY"):
        return os.environ.get("MUJOCO_GL")
    for backend, libs in (("egl", ("EGL_nvidia", "EGL")), ("osmesa", ("OSMesa",))):
        if all(ctypes.util.find_library(lib) for lib in libs):
            os.environ["MUJOCO_GL"] = backend
            os.environ.setdefault("PYOPENGL_PLATFORM", backend)
            return backend
    return None
