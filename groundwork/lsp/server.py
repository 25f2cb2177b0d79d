"""The language server: the live lexicons, the client's options, and checking after a pause."""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from lsprotocol import types
from pydantic import ValidationError
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path, uri_scheme

from groundwork import DISTRIBUTION
from groundwork.lsp import completion, diagnostics, fixes, hover, navigation, rename, symbols
from groundwork.lsp.lexicons import Lexicons, LiveLexicon, Settings
from groundwork.lsp.text import Text
from kb.diagnostics import Diagnostic


@dataclass(frozen=True)
class Cursor:
    """A name under the cursor: the lexicon, the file and its text, the name and where it is."""

    lexicon: LiveLexicon
    file: str
    text: Text
    name: str
    line: int
    column: int

    @property
    def range(self) -> types.Range:
        return self.text.range(self.line, self.column, len(self.name))


DEBOUNCE_SECONDS = 0.03
"""How long the server waits after a change for the next one before checking the lexicon:
keystrokes closer together than this are checked once (a check after an edit of a
10,000-word file costs about 0.02 s of CPU, a first check 0.15 s, benchmarks/bench_lsp.py)."""


def _version() -> str:
    try:
        return version(DISTRIBUTION)
    except PackageNotFoundError:
        return "unknown"


class KbServer(LanguageServer):
    """Diagnostics, navigation, hovers, completion, renames and quick fixes for lexicons."""

    def __init__(self) -> None:
        super().__init__(
            "kb", _version(), text_document_sync_kind=types.TextDocumentSyncKind.Incremental
        )
        self.settings = Settings()
        self.lexicons = Lexicons()
        self.published: dict[str, tuple[int | None, tuple[Diagnostic, ...]]] = {}
        """What was last published for each file, so that an unchanged list is not sent again."""
        self._pending: dict[str, asyncio.TimerHandle] = {}

    # -- files and URIs ------------------------------------------------------------------------

    @staticmethod
    def file_of(uri: str) -> str:
        """The path kb shows for the document (its URI when it is no file on disk)."""
        path = to_fs_path(uri) if uri_scheme(uri) == "file" else None
        return str(Path(path)) if path else uri

    @staticmethod
    def is_path(file: str) -> bool:
        return Path(file).is_absolute()

    def uri_of(self, file: str) -> str:
        return (from_fs_path(file) or file) if self.is_path(file) else file

    def buffers(self) -> dict[str, str]:
        """The text of every open document, by the path kb shows for it."""
        return {
            self.file_of(uri): document.source
            for uri, document in self.workspace.text_documents.items()
        }

    def version_of(self, file: str) -> int | None:
        document = self.workspace.text_documents.get(self.uri_of(file))
        return document.version if document is not None else None

    def location(
        self, lexicon: LiveLexicon, file: str, line: int, column: int, length: int
    ) -> types.Location:
        """The LSP location of ``length`` characters at kb's ``line``:``column`` of ``file``."""
        text = lexicon.text(file) or Text("", self.workspace.position_codec)
        return types.Location(uri=self.uri_of(file), range=text.range(line, column, length))

    def at_cursor(self, uri: str, position: types.Position) -> Cursor | None:
        """The name under the cursor, in the document's checked lexicon."""
        lexicon = self.lexicon_of(uri)
        file = self.file_of(uri)
        text = lexicon.text(file)
        found = text.name_at(position) if text is not None else None
        if text is None or found is None:
            return None
        name, line, column = found
        return Cursor(lexicon, file, text, name, line, column)

    # -- checking ------------------------------------------------------------------------------

    def configure(self, options: object) -> str | None:
        """Take the client's options; what is wrong with them, if anything (defaults then)."""
        try:
            self.settings = Settings.model_validate(options or {})
        except ValidationError as error:
            problems = "; ".join(
                f"{'.'.join(map(str, e['loc'])) or 'options'}: {e['msg']}" for e in error.errors()
            )
            return f"kb lsp: initializationOptions ignored ({problems})"
        return None

    def lexicon_of(self, uri: str) -> LiveLexicon:
        """The checked lexicon of the document, checked now if a change is waiting."""
        file = self.file_of(uri)
        lexicon = self.lexicons.owner(file) or self.lexicons.of(file, self.is_path(file))
        if lexicon.reading is None or lexicon.key in self._pending:
            self.check(lexicon)
        return lexicon

    def check(self, lexicon: LiveLexicon) -> None:
        """Check the lexicon now and publish what changed."""
        pending = self._pending.pop(lexicon.key, None)
        if pending is not None:
            pending.cancel()
        lexicon.check(self.buffers(), self.settings, self.workspace.position_codec)
        diagnostics.publish(self, lexicon)

    def check_later(self, lexicon: LiveLexicon) -> None:
        """Check the lexicon once no change came for ``DEBOUNCE_SECONDS``."""
        pending = self._pending.pop(lexicon.key, None)
        if pending is not None:
            pending.cancel()
        loop = asyncio.get_running_loop()
        self._pending[lexicon.key] = loop.call_later(DEBOUNCE_SECONDS, self.check, lexicon)

    def forget(self, lexicon: LiveLexicon) -> None:
        """Drop a lexicon none of whose files is open, and its diagnostics."""
        pending = self._pending.pop(lexicon.key, None)
        if pending is not None:
            pending.cancel()
        del self.lexicons.live[lexicon.key]
        for file in lexicon.files:
            owner = self.lexicons.owner(file)
            if owner is None:
                diagnostics.clear(self, file)
            else:  # a lexicon of a directory above reports on the file again
                self.check_later(owner)


FEATURES: tuple[Callable[[KbServer], None], ...] = (
    diagnostics.register,
    navigation.register,
    hover.register,
    completion.register,
    rename.register,
    fixes.register,
    symbols.register,
)


def make_server() -> KbServer:
    server = KbServer()

    @server.feature(types.INITIALIZE)
    def initialize(params: types.InitializeParams) -> None:
        problem = server.configure(params.initialization_options)
        if problem is not None:
            server.window_log_message(
                types.LogMessageParams(type=types.MessageType.Warning, message=problem)
            )

    for register in FEATURES:
        register(server)
    return server


def serve() -> None:
    """Serve lexicons over standard input and output until the client says exit."""
    make_server().start_io()
