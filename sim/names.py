"""The names of the default embodiment's motor programs.

This module imports nothing heavy: ``kb validate`` checks a lexicon's motor programs against
these names without loading PyBullet. The programs themselves live in the rest of ``sim``.
"""

MOTOR_PROGRAM_NAMES: tuple[str, ...] = (
    "push",
    "pull",
    "grasp",
    "release",
    "stop",
    "smile",
    "frown",
    "neutral",
    "move_arm_away",
    "move_arm_toward",
    "open_hand",
    "close_hand",
    "perceive",
)
"""Motor programs every embodiment provides (iCub's action primitives, the paper's Section IV.B,
and PERCEIVE, which measures the object for the decision of Section III.A)."""
