"""Errors of rendering and viewing."""

from mjx_tamp.errors import MjxTampError


class RenderError(MjxTampError, ValueError):
    """A render request that cannot be met (output suffix, instance range, seed index)."""


class NoDisplayError(MjxTampError, RuntimeError):
    """The interactive viewer was asked for where no display (or no windowing GL) is available."""
