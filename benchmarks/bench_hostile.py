"""How many hostile inputs the hardening tests try, and how many end in anything but our own
clean error (the target: none).

Runs tests/test_hostile.py (the corpus of tests/data/hostile/, special files, damaged
checkpoints, unwritable outputs) and tests/test_fuzz.py with ``--examples`` generated inputs
per format, and prints the count of each beside its failures.

    python benchmarks/bench_hostile.py --examples 1000
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=1000, help="generated inputs per format")
    args = parser.parse_args()
    env = {**os.environ, "GROUNDWORK_FUZZ_EXAMPLES": str(args.examples)}
    command = [
        sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
        "--hypothesis-show-statistics", "-rN",
        "tests/test_hostile.py", "tests/test_fuzz.py",
    ]  # fmt: skip
    result = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True)
    output = result.stdout + result.stderr
    generated = {
        name: int(count)
        for name, count in re.findall(
            r"tests/test_fuzz.py::(\w+):\n\n  - during generate phase .*?\n    - (\d+) passing",
            output,
            flags=re.S,
        )
    }
    failed = re.search(r"(\d+) failed", output)
    collected = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "--collect-only", "tests/test_hostile.py"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    ).stdout
    fixed = sum("[" in line for line in collected.splitlines())  # one parametrised case each
    print(f"fixed hostile cases (corpus, special files, checkpoints, outputs): {fixed}")
    for name, count in generated.items():
        kind = name.removeprefix("test_").removesuffix("_raise_only_our_errors")
        print(f"generated {kind}: {count}")
    total = fixed + sum(generated.values())
    failures = int(failed.group(1)) if failed else 0
    print(f"hostile inputs tried: {total}; tests failing: {failures} (target: 0)")
    sys.exit(0 if failures == 0 and result.returncode == 0 else 1)


if __name__ == "__main__":
    main()
