"""Error types of the learners package. Every message says what is wrong and what to do."""


class LearnerError(ValueError):
    """A dataset, configuration or run directory the learners cannot use."""


class NonFiniteLossError(LearnerError):
    """Training produced a NaN or infinite loss; the last good checkpoint is kept."""

    def __init__(self, message: str, epoch: int, seeds: list[int], last_checkpoint: str | None):
        super().__init__(message)
        self.epoch = epoch
        self.seeds = seeds
        self.last_checkpoint = last_checkpoint
