"""``sim`` loads its parts on first use, and every one of them is there when asked for."""

from __future__ import annotations

import subprocess
import sys

import pytest

import sim


def _fresh(code: str) -> str:
    """What ``code`` prints in a new interpreter (nothing of ``sim`` imported before it)."""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return done.stdout.strip()


def test_the_motor_program_names_load_none_of_the_simulator():
    code = "import sys, sim.names; print(sorted(m for m in sys.modules if m.startswith('sim')))"
    assert _fresh(code) == "['sim', 'sim.names']"


def test_names_and_submodules_are_there_on_first_use_in_a_fresh_process():
    code = "import sim; print(sim.Simulator.__name__, sim.run.object_start.__name__)"
    assert _fresh(code) == "Simulator object_start"


@pytest.mark.parametrize("name", sim.__all__)
def test_every_public_name_resolves(name):
    assert getattr(sim, name) is not None


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'simulater'"):
        _ = sim.simulater
