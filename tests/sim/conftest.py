from pathlib import Path

import pytest

import kb


@pytest.fixture(scope="session")
def word_plans() -> dict[str, list[str]]:
    """Each word of the paper's lexicon -> the motor programs of its expansion."""
    base = kb.load()
    return {word: [base[p].motor for p in base.expand(word).sequence] for word in base.names}


@pytest.fixture
def scene_file(tmp_path: Path):
    """Write a scene YAML file under tmp_path and return its path."""

    def _write(text: str) -> Path:
        path = tmp_path / "scene.yaml"
        path.write_text(text, encoding="utf-8")
        return path

    return _write
