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


def test_cached_tells_a_compiled_kernel_from_one_never_compiled(tmp_path, monkeypatch):
    import sys

    from numba import njit

    import kb
    import net
    from net import compiled, kernel

    net.train(kb.load(), net.TrainingConfig(iterations=2), seeds=[0])  # compiles or loads
    assert groundwork.jit.cached(kernel.compiled_train(1))
    assert compiled.ready(net.TrainingConfig(), 1)

    module = tmp_path / "fresh_kernel.py"  # a kernel nobody compiled: its own source file
    module.write_text("def twice(x):\n    return 2 * x\n", encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    import fresh_kernel

    fresh = njit(**groundwork.jit.JIT)(fresh_kernel.twice)
    assert not groundwork.jit.cached(fresh)
    assert fresh(3) == 6
    assert groundwork.jit.cached(fresh)
    sys.modules.pop("fresh_kernel")
