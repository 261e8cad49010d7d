"""Error types. Every error says what is wrong and what to do about it."""


class MjxTampError(Exception):
    """Base class of all errors raised on purpose by mjx_tamp."""


class SceneError(MjxTampError, ValueError):
    """A scene request that cannot be built (too many objects, overlapping poses, bad sizes)."""


class ActionError(MjxTampError, ValueError):
    """An action of the wrong shape or with non-finite entries."""


class DatasetError(MjxTampError, ValueError):
    """A dataset file that is missing keys, has wrong shapes, NaNs or empty demos."""


class PlanningError(MjxTampError, ValueError):
    """A malformed planning problem (not an unsolved one: that is a result, not an error)."""
