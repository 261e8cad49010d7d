"""mjx_tamp picks MuJoCo's headless GL backend (OSMesa or EGL) on import; MuJoCo reads it once, at its own
import, so mjx_tamp must come first: before any test module here imports mujoco."""

import mjx_tamp  # noqa: F401
