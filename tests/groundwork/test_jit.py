"""Every compiled kernel caches where a user's caches go, never into the source tree."""

from __future__ import annotations

import ast
from pathlib import Path

import groundwork.jit

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("groundwork", "kb", "net", "sim")


def _jit_calls(tree: ast.AST) -> list[ast.Call]:
    return [
        node
        for node in ast.walk(tree)
        if isinstance(node, ast.Call)
        and getattr(node.func, "id", getattr(node.func, "attr", None)) in ("njit", "jit")
    ]


def test_every_kernel_takes_the_shared_options():
    offenders = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            for call in _jit_calls(tree):
                spread = [k.value for k in call.keywords if k.arg is None]
                if not any(getattr(value, "id", None) == "JIT" for value in spread):
                    offenders.append(f"{path.relative_to(ROOT)}:{call.lineno}")
    assert not offenders, f"kernels not decorated with groundwork.jit.JIT: {offenders}"


def test_the_cache_is_outside_the_source_tree():
    import numba

    cache = Path(numba.config.CACHE_DIR).resolve()
    assert groundwork.jit.JIT["cache"] is True
    assert not cache.is_relative_to(ROOT), cache
