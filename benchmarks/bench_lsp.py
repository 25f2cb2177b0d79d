"""Benchmark of ``kb lsp``: how soon the diagnostics of a change are published.

    python benchmarks/bench_lsp.py                  # 10,000 words, 40 edits a case
    python benchmarks/bench_lsp.py --words 30000 --edits 20

A real client (pygls's) starts ``kb lsp`` over stdio, opens a generated lexicon (bench_kb's:
a tenth primitives, the rest over 6 levels) and edits one line at a time as an editor does
(an incremental change of one line): each edit makes a description name an undefined word,
the next puts it back, so every edit changes what is reported. The latency of an edit is the
wall time from sending the change to receiving the diagnostics published for that version of
the document; it includes the server's pause for more typing (``DEBOUNCE_SECONDS``). Beside
it, the server's own CPU time for the edit (from /proc), which other processes on a busy
machine inflate less than the wall time.

Cases: the lexicon in one file; the same words over 10 files, an edit in one of them (the
others are not parsed again); a burst of 5 keystrokes 20 ms apart (latency from the last).
Last, kb's own full parse and checks of the one-file lexicon in the benchmark's process: what
a change would cost if the file were read whole (the server reads again only the entries an
edit touched, ``kb.reread``). Target (issue 22): published within 300 ms of a change on a
10,000-word lexicon.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from bench_kb import generate, render
from lsprotocol import types
from pygls.lsp.client import LanguageClient
from pygls.uris import from_fs_path

from groundwork.lsp.server import DEBOUNCE_SECONDS
from kb.load import check_parsed
from kb.performance import paused_gc
from kb.source import parse_text
from sim.names import MOTOR_PROGRAM_NAMES

KB_LSP = [sys.executable, "-c", "from groundwork.cli import main; main()", "lsp"]
TARGET_SECONDS = 0.3


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of process ``pid`` so far (Linux's /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class Bench:
    """A client that records when each version's diagnostics arrive."""

    def __init__(self) -> None:
        self.client = LanguageClient("bench-lsp", "1")
        self.waiting: dict[tuple[str, int | None], asyncio.Future[float]] = {}

        @self.client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        def published(params: types.PublishDiagnosticsParams) -> None:
            future = self.waiting.pop((params.uri, params.version), None)
            if future is not None and not future.done():
                future.set_result(time.perf_counter())

    def expect(self, uri: str, version: int) -> asyncio.Future[float]:
        future = asyncio.get_running_loop().create_future()
        self.waiting[(uri, version)] = future
        return future

    @property
    def cpu(self) -> float:
        """The server's CPU time so far."""
        assert self.client._server is not None
        return cpu_seconds(self.client._server.pid)

    async def start(self) -> None:
        await self.client.start_io(*KB_LSP)
        await self.client.initialize_async(
            types.InitializeParams(capabilities=types.ClientCapabilities())
        )
        self.client.initialized(types.InitializedParams())

    async def stop(self) -> None:
        await self.client.shutdown_async(None)
        self.client.exit(None)
        await self.client.stop()

    async def open(self, path: Path) -> float:
        uri = from_fs_path(str(path))
        arrived = self.expect(uri, 1)
        sent = time.perf_counter()
        self.client.text_document_did_open(
            types.DidOpenTextDocumentParams(
                text_document=types.TextDocumentItem(
                    uri=uri, language_id="yaml", version=1, text=path.read_text()
                )
            )
        )
        return await asyncio.wait_for(arrived, 60) - sent

    def change_line(self, uri: str, version: int, line: int, old: str, new: str) -> None:
        self.client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=version),
                content_changes=[
                    types.TextDocumentContentChangePartial(
                        range=types.Range(
                            start=types.Position(line=line, character=0),
                            end=types.Position(line=line, character=len(old)),
                        ),
                        text=new,
                    )
                ],
            )
        )


def edits(text: str, count: int) -> list[tuple[int, str, str]]:
    """``count`` (line, before, after) edits of description lines spread over the file: each
    odd one makes the line's first description word undefined, each even one restores it."""
    lines = text.split("\n")
    candidates = [i for i, line in enumerate(lines) if " and " in line and "{" not in line]
    step = max(len(candidates) // (count // 2 + 1), 1)
    chosen = candidates[step::step][: count // 2]
    found = []
    for number in chosen:
        line = lines[number]
        name, description = line.split(": ", 1)
        broken = f"{name}: UNDEFINED_{description}"
        found += [(number, line, broken), (number, broken, line)]
    return found


async def measure(
    bench: Bench, path: Path, count: int, burst: int = 1
) -> tuple[list[float], list[float]]:
    """Latency of each edit of ``path`` (of the last keystroke of a burst), and the server's
    CPU time for it (all its keystrokes)."""
    uri = from_fs_path(str(path))
    version = 1
    latencies, cpu = [], []
    for number, before, after in edits(path.read_text(), count):
        # a burst types the new line one prefix at a time, 20 ms apart
        steps = [after[: len(after) - k] for k in range(burst - 1, -1, -1)]
        current = before
        cpu_before = bench.cpu
        for index, typed in enumerate(steps):
            version += 1
            if index == len(steps) - 1:
                arrived = bench.expect(uri, version)
                sent = time.perf_counter()
            bench.change_line(uri, version, number, current, typed)
            current = typed
            if index < len(steps) - 1:
                await asyncio.sleep(0.02)
        latencies.append(await asyncio.wait_for(arrived, 60) - sent)
        cpu.append(bench.cpu - cpu_before)
        await asyncio.sleep(0.05)  # the next edit comes after this one was seen
    return latencies, cpu


def kb_floor(path: Path, repeats: int = 10) -> tuple[float, float]:
    """Median wall and CPU time of kb's own full parse and checks of ``path`` in this process:
    what a change would cost the server if it read the whole file again."""
    text = path.read_text()
    walls, cpus = [], []
    for _ in range(repeats):
        wall, cpu = time.perf_counter(), time.process_time()
        with paused_gc():
            parsed = parse_text(text, str(path))
        check_parsed([parsed], motors=MOTOR_PROGRAM_NAMES)
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return statistics.median(walls), statistics.median(cpus)


def row(case: str, measured: tuple[list[float], list[float]]) -> str:
    latencies, cpu = measured
    ms = sorted(1000 * x for x in latencies)
    p95 = ms[min(len(ms) - 1, round(0.95 * (len(ms) - 1)))]
    verdict = "ok" if max(ms) <= 1000 * TARGET_SECONDS else "OVER"
    return (
        f"{case:<34} {len(ms):>5} {statistics.median(ms):>7.0f} {p95:>6.0f} {max(ms):>6.0f}"
        f" {1000 * statistics.median(cpu):>8.0f}   {verdict}"
    )


async def main(words: int, count: int, seed: int) -> None:
    primitives, descriptions = generate(words, 6, seed)
    with tempfile.TemporaryDirectory() as tmp:
        one = Path(tmp, "one")
        one.mkdir()
        whole = render(primitives, descriptions, seed)
        (one / "lexicon.yaml").write_text(whole)
        split = Path(tmp, "split")
        split.mkdir()
        # the same words in 10 files: the primitives in the first, the levels after it
        lines = whole.split("\n")
        start = lines.index("words:") + 1
        (split / "00.yaml").write_text("\n".join(lines[: start - 1]) + "\n")
        body = lines[start:]
        size = len(body) // 9 + 1
        for part in range(9):
            chunk = body[part * size : (part + 1) * size]
            (split / f"{part + 1:02d}.yaml").write_text("words:\n" + "\n".join(chunk) + "\n")
        bench = Bench()
        await bench.start()
        print(f"kb lsp, {words:,} words, debounce {1000 * DEBOUNCE_SECONDS:.0f} ms; ms per edit")
        print(f"{'case':<34} {'edits':>5} {'median':>7} {'p95':>6} {'max':>6} {'CPU med':>8}")
        opened = await bench.open(one / "lexicon.yaml")
        print(f"{'open, one file (first check)':<34} {1:>5} {1000 * opened:>7.0f}")
        print(row("one file, one line changed", await measure(bench, one / "lexicon.yaml", count)))
        print(
            row(
                "one file, 5 keystrokes 20 ms apart",
                await measure(bench, one / "lexicon.yaml", count, burst=5),
            )
        )
        await bench.open(split / "05.yaml")
        split_latencies = await measure(bench, split / "05.yaml", count)
        print(row("10 files, a line of one changed", split_latencies))
        await bench.stop()
        wall, cpu = kb_floor(one / "lexicon.yaml")
        print(
            f"{'kb full read + checks, one file':<34} {10:>5} {1000 * wall:>7.0f}"
            f" {'':>6} {'':>6} {1000 * cpu:>8.0f}"
        )
    print(f"target: every edit's diagnostics within {1000 * TARGET_SECONDS:.0f} ms (wall)")
    print(f"load average while it ran: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--words", type=int, default=10_000)
    parser.add_argument("--edits", type=int, default=40, help="Edits per case (even).")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    asyncio.run(main(args.words, args.edits, args.seed))
