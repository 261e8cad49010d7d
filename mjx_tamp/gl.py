"""Pick a headless OpenGL backend for MuJoCo's renderer before mujoco is imported.

MuJoCo reads MUJOCO_GL once, at import. When it is unset and there is no display, use EGL where an
EGL vendor library is installed (GPU machines) and OSMesa where libOSMesa is (CPU machines: Debian's
`libosmesa6`). A user's own MUJOCO_GL always wins.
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
    for backend, lib in (("egl", "EGL_nvidia"), ("osmesa", "OSMesa"), ("egl", "EGL")):
        if ctypes.util.find_library(lib):
            os.environ["MUJOCO_GL"] = backend
            os.environ.setdefault("PYOPENGL_PLATFORM", backend)
            return backend
    return None
