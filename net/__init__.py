"""The grounding network: trained level by level, by direct grounding then grounding transfer.

Two architectures (``net.architecture.ARCHITECTURES``): the 2011 network (``model: mlp``, a set
of primitives per word) and a recurrent one (``model: recurrent``, a sequence). Importing
``net`` does not import torch: training runs in compiled numpy code, and torch is loaded only
for the modules a user holds (``GroundedNet``, ``RecurrentNet``, ``run.network``,
``load_checkpoint``).

>>> import kb, net
>>> run = net.train(kb.load(), net.TrainingConfig(iterations=3000), seeds=[0])
>>> run.network(0).active_primitives("ACCEPT")
('GRASP', 'STOP', 'SMILE')
"""

import os
from typing import TYPE_CHECKING

from net.architecture import ACTIVE_THRESHOLD, ARCHITECTURES, Network
from net.checkpoint import load_checkpoint, save_checkpoint, write_checkpoint
from net.config import TrainingConfig, load_config
from net.curriculum import train
from net.errors import CheckpointError, ConfigError
from net.results import LevelResult, TrainingRun


def _same_torch_kernels_on_every_cpu() -> None:
    """Ask torch for its AVX2 kernels on any CPU that has AVX2 and FMA (unless
    ``ATEN_CPU_CAPABILITY`` says otherwise). torch compiles its vectorised kernels for several
    CPUs and picks one at its first operation: with AVX-512 an elementwise operation does 32
    floats at a time (16 with AVX2) and leaves the rest to a scalar loop whose sigmoid rounds
    otherwise, so the same dictionary training gave other weights on an AVX2 CPU. It must be
    asked before torch's first operation (importing net imports no torch); a CPU without AVX2
    must not ask (torch would run AVX2 code on it). The CPU's features are numpy's (what it
    detected, whatever ``NPY_DISABLE_CPU_FEATURES`` turned off), already loaded."""
    try:
        from numpy._core._multiarray_umath import __cpu_features__
    except ImportError:  # numpy 1
        from numpy.core._multiarray_umath import __cpu_features__
    if __cpu_features__.get("AVX2") and __cpu_features__.get("FMA3"):
        os.environ.setdefault("ATEN_CPU_CAPABILITY", "avx2")


_same_torch_kernels_on_every_cpu()

if TYPE_CHECKING:
    from net.model import GroundedNet
    from net.recurrent_model import RecurrentNet

_MODULES = {"GroundedNet": "net.model", "RecurrentNet": "net.recurrent_model"}


def __getattr__(name: str) -> object:
    """The torch modules, imported (with torch) only when asked for."""
    if name in _MODULES:
        import importlib

        return getattr(importlib.import_module(_MODULES[name]), name)
    raise AttributeError(f"module 'net' has no attribute {name!r}")


__all__ = [
    "ACTIVE_THRESHOLD",
    "ARCHITECTURES",
    "CheckpointError",
    "ConfigError",
    "GroundedNet",
    "LevelResult",
    "Network",
    "RecurrentNet",
    "TrainingConfig",
    "TrainingRun",
    "load_checkpoint",
    "load_config",
    "save_checkpoint",
    "train",
    "write_checkpoint",
]
