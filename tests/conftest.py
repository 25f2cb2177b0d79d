"""Fixtures every part's tests share."""

from pathlib import Path

import pytest
from click.testing import CliRunner


@pytest.fixture
def runner() -> CliRunner:
    """Runs ``kb`` commands in-process, as a user would type them."""
    return CliRunner()


@pytest.fixture
def write(tmp_path: Path):
    """Write a lexicon file under tmp_path and return its path."""

    def _write(text: str, name: str = "lexicon.yaml") -> Path:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return path

    return _write
