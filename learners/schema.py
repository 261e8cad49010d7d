"""The robomimic-format dataset schema consumed by the learners: keys, shapes, dtypes.

Layout of one file (robomimic `docs/datasets/overview.md`):

    data                     attrs: total (int, number of transitions), env_args (JSON string)
    data/demo_<i>            attrs: num_samples = T
        obs/<key>            (T, dim) float32      observation at step t
        next_obs/<key>       (T, dim) float32      observation at step t + 1
        actions              (T, 7)   float32 in [-1, 1]
        rewards              (T,)     float32 (dense)
        dones                (T,)     1 at the last step
        states               (T, D)   float64 simulator states (not used for learning)
    mask/train, mask/valid   byte strings of demo names (90 % / 10 %)

The observation is the concatenation of `OBS_KEYS` in order (14-D); the goal is the concatenation of
`GOAL_KEYS` (3-D, the relabeled final object position, constant over a demo).
"""

OBS_KEYS: tuple[str, ...] = ("eef_pos", "eef_quat", "object_pos", "object_quat")
GOAL_KEYS: tuple[str, ...] = ("goal_pos",)
ACTION_DIM = 7

# Width of every known per-step key; other keys take the width found in the file.
KEY_DIMS: dict[str, int] = {
    "eef_pos": 3,       # end-effector position in the robot base frame [m]
    "eef_quat": 4,      # end-effector orientation (w, x, y, z)
    "object_pos": 3,    # object position in the robot base frame [m]
    "object_quat": 4,   # object orientation (w, x, y, z)
    "goal_pos": 3,      # relabeled goal: final object position [m]
}

TRAIN_FILTER = "train"
VALID_FILTER = "valid"
