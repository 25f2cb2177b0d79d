"""The grounding network: trained level by level, by direct grounding then grounding transfer.

>>> import kb, net
>>> run = net.train(kb.load(), net.TrainingConfig(iterations=3000), seeds=[0])
>>> run.network(0).active_primitives("ACCEPT")
('GRASP', 'STOP', 'SMILE')
"""

from net.checkpoint import load_checkpoint, save_checkpoint, write_checkpoint
from net.config import TrainingConfig, load_config
from net.curriculum import train
from net.errors import CheckpointError, ConfigError
from net.model import ACTIVE_THRESHOLD, GroundedNet
from net.results import LevelResult, TrainingRun

__all__ = [
    "ACTIVE_THRESHOLD",
    "CheckpointError",
    "ConfigError",
    "GroundedNet",
    "LevelResult",
    "TrainingConfig",
    "TrainingRun",
    "load_checkpoint",
    "load_config",
    "save_checkpoint",
    "train",
    "write_checkpoint",
]
