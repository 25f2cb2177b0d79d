"""The pre-commit hook runs ``kb validate`` in another repository (``pre-commit try-repo``)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(shutil.which("git") is None, reason="pre-commit needs git"),
]


def git(repo: Path, *arguments: str) -> None:
    subprocess.run(["git", *arguments], cwd=repo, check=True, capture_output=True)


@pytest.fixture
def hook_repo(tmp_path: Path) -> Path:
    """A git copy of this repository's hook definition (try-repo needs a git repository)."""
    pytest.importorskip("pre_commit")
    repo = tmp_path / "hooks"
    repo.mkdir()
    shutil.copy(ROOT / ".pre-commit-hooks.yaml", repo)
    git(repo, "init", "-q")
    git(repo, "add", ".")
    git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "hooks")
    return repo


def try_repo(hook_repo: Path, project: Path) -> subprocess.CompletedProcess[str]:
    bin_dir = str(Path(sys.executable).parent)  # the kb installed beside this Python
    env = {
        **os.environ,
        "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}",
        "PRE_COMMIT_HOME": str(project.parent / "cache"),
    }
    return subprocess.run(
        [sys.executable, "-m", "pre_commit", "try-repo", str(hook_repo), "kb-validate-system",
         "--all-files"],
        cwd=project, env=env, capture_output=True, text=True, check=False, timeout=300,
    )  # fmt: skip


def test_the_hook_passes_a_clean_lexicon_and_fails_a_broken_one(hook_repo, tmp_path):
    project = tmp_path / "project"
    (project / "lexicon").mkdir(parents=True)
    lexicon = project / "lexicon" / "words.yaml"
    lexicon.write_text("primitives: {GRASP: grasp, STOP: stop}\nwords: {KEEP: GRASP and STOP}\n")
    git(project, "init", "-q")
    git(project, "add", ".")

    clean = try_repo(hook_repo, project)
    assert clean.returncode == 0, clean.stdout + clean.stderr
    assert "Passed" in clean.stdout

    lexicon.write_text("primitives: {GRASP: grasp, STOP: stop}\nwords: {KEEP: GRAPS and STOP}\n")
    git(project, "add", ".")
    broken = try_repo(hook_repo, project)
    assert broken.returncode == 1
    assert "Failed" in broken.stdout
    assert "lexicon/words.yaml:2:15: E004 undefined word 'GRAPS'" in broken.stdout
