"""A pytest plugin for ``bench_hostile.py --rev``: what each hostile case's commands did.

Loaded with ``-p hostile_probe`` in a subprocess per case; it records every ``kb`` command the
test ran in-process (exit status, an exception that escaped), every subprocess it ran, whether
it expected an exception (``pytest.raises``), and how the test ended, as one JSON line appended
to the file named by ``$HOSTILE_PROBE``.
"""

from __future__ import annotations

import json
import os
import subprocess
from typing import Any

import click.testing
import pytest

_calls: list[dict[str, Any]] = []
_expects_error = [False]


def _record(result: click.testing.Result) -> click.testing.Result:
    escaped = result.exception is not None and not isinstance(result.exception, SystemExit)
    _calls.append(
        {
            "exit": result.exit_code,
            "traceback": escaped or "Traceback" in result.output,
        }
    )
    return result


_invoke = click.testing.CliRunner.invoke
_run = subprocess.run
_raises = pytest.raises


def _probed_invoke(self: click.testing.CliRunner, *args: Any, **kwargs: Any) -> Any:
    return _record(_invoke(self, *args, **kwargs))


def _probed_run(*args: Any, **kwargs: Any) -> Any:
    done = _run(*args, **kwargs)
    output = (done.stdout or "") + (done.stderr or "") if kwargs.get("text") else ""
    _calls.append({"exit": done.returncode, "traceback": "Traceback" in output})
    return done


def _probed_raises(*args: Any, **kwargs: Any) -> Any:
    _expects_error[0] = True
    return _raises(*args, **kwargs)


click.testing.CliRunner.invoke = _probed_invoke  # type: ignore[method-assign]
subprocess.run = _probed_run  # type: ignore[assignment]
pytest.raises = _probed_raises  # type: ignore[assignment]


def _ours(error: BaseException) -> bool:
    try:
        from groundwork.errors import GroundworkError
    except ImportError:  # a revision before the one hierarchy
        return False
    return isinstance(error, (GroundworkError, click.ClickException))


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[None]) -> Any:
    outcome = yield
    report = outcome.get_result()
    if report.when != "call" and not (report.when == "setup" and report.failed):
        return
    error = call.excinfo.value if call.excinfo is not None else None
    line = {
        "test": item.nodeid,
        "outcome": report.outcome,
        "when": report.when,
        "calls": _calls,
        "expects_error": _expects_error[0],
        "error": None if error is None else type(error).__name__,
        "assertion": isinstance(error, AssertionError) or type(error).__name__ == "Failed",
        "ours": error is not None and _ours(error),
    }
    with open(os.environ["HOSTILE_PROBE"], "a", encoding="utf-8") as log:
        log.write(json.dumps(line) + "\n")
