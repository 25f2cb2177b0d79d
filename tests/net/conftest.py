import pytest

import kb

FOUR_LEVELS = """\
name: four-levels
primitives:
  PUSH: push
  PULL: pull
  GRASP: grasp
  RELEASE: release
  STOP: stop
  SMILE: smile
words:
  KEEP: GRASP and STOP
  GIVE: GRASP and PUSH and RELEASE
  ACCEPT: KEEP and SMILE
  OFFER: GIVE and SMILE
  WELCOME: ACCEPT and PULL
"""
"""BG, HG1 (KEEP GIVE), HG2 (ACCEPT OFFER), HG3 (WELCOME)."""

TWO_LEVELS = """\
name: two-levels
primitives: {GRASP: grasp, STOP: stop, SMILE: smile}
words:
  KEEP: GRASP and STOP
"""


@pytest.fixture(scope="session")
def paper() -> kb.KnowledgeBase:
    return kb.load()


@pytest.fixture(scope="session")
def four_levels() -> kb.KnowledgeBase:
    return kb.loads(FOUR_LEVELS)


@pytest.fixture(scope="session")
def two_levels() -> kb.KnowledgeBase:
    return kb.loads(TWO_LEVELS)


@pytest.fixture
def four_levels_file(tmp_path):
    path = tmp_path / "four-levels.yaml"
    path.write_text(FOUR_LEVELS, encoding="utf-8")
    return path
