"""Online goal-conditioned RL on vectorized MJX push environments: TQC + HER (learners.tqc, learners.her).

`mjx_tamp.online.train.train_online(OnlineConfig(instances=FILE), out_dir)` trains a resumable run
(that module imports MJX). The pieces: the configuration (config.py), the contact kinds counted for
safety (collisions.py), the jitted training round (program.py), the host loop (fit.py) and the
`mjx-tamp train tqc` command (cli.py).
"""

from mjx_tamp.online.config import OnlineConfig, OnlineConfigError, with_overrides
from mjx_tamp.online.fit import OnlineResult, fit

__all__ = ["OnlineConfig", "OnlineConfigError", "OnlineResult", "fit", "with_overrides"]
