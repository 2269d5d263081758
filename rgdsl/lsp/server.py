"""The ``.rg`` language server (``rgc lsp``): pygls wiring of the features in this package.

Diagnostics are published when a document opens and, debounced, after changes: each change
restarts a short timer (``debounce_ms``, 50 by default, set through the client's
``initializationOptions``), and only when it runs out is the text compiled, off the event
loop, so a burst of keystrokes costs one compile and requests are still answered meanwhile.
A result is published only if the document has not changed since it was started.

Requests (hover, definition, completion, ...) always see the current text: if the cached
analysis is older than the document, it is recomputed on the spot. The server's state is
one :class:`Workspace` object owned by the server instance; there is no module-level state.
"""

from __future__ import annotations

import asyncio
import functools
from dataclasses import dataclass, field

from lsprotocol import types
from pygls.lsp.server import LanguageServer
from pygls.uris import to_fs_path

from rgdsl import __version__
from rgdsl.diag import RgError
from rgdsl.lsp.actions import fixes_for
from rgdsl.lsp.analysis import Analysis, analyse_text
from rgdsl.lsp.complete import complete
from rgdsl.lsp.convert import to_lsp
from rgdsl.lsp.hover import DesignCounts, attribute_hover, hover_text
from rgdsl.lsp.incremental import ParseCache
from rgdsl.lsp.index import Index, Ref
from rgdsl.lsp.outline import document_symbols
from rgdsl.lsp.rename import RenameRefused, check_renamable, rename_spans

__all__ = ["DEFAULT_DEBOUNCE_MS", "RgLanguageServer", "create_server"]

DEFAULT_DEBOUNCE_MS = 50


@dataclass
class _Job:
    """The pending compile of one document: its debounce timer, then the compile itself."""

    timer: asyncio.Task[None] | None = None
    compiling: bool = False
    again: bool = False


@dataclass
class Workspace:
    """Per-server state: the latest analysis of each open document and pending compiles."""

    debounce_s: float = DEFAULT_DEBOUNCE_MS / 1000
    analyses: dict[str, Analysis] = field(default_factory=dict)
    pending: dict[str, _Job] = field(default_factory=dict)
    open: set[str] = field(default_factory=set)
    counts: DesignCounts = field(default_factory=DesignCounts)
    trees: ParseCache = field(default_factory=ParseCache)


class RgLanguageServer(LanguageServer):
    def __init__(self) -> None:
        super().__init__("rgc-lsp", __version__)
        self.state = Workspace()

    # ---- analyses ------------------------------------------------------------------------
    def _encoding(self) -> str:
        enc = self.workspace.position_encoding
        return str(getattr(enc, "value", enc) or "utf-16")

    def _path(self, uri: str) -> str:
        return to_fs_path(uri) or uri

    def analyse(self, uri: str) -> Analysis:
        """The analysis of the document as it is now (cached per version)."""
        doc = self.workspace.get_text_document(uri)
        cached = self.state.analyses.get(uri)
        if cached is not None and cached.version == doc.version and cached.text == doc.source:
            return cached
        a = analyse_text(
            doc.source,
            path=self._path(uri),
            version=doc.version,
            encoding=self._encoding(),
            trees=self.state.trees,
        )
        self._store(uri, a)
        return a

    def _store(self, uri: str, a: Analysis) -> None:
        self.state.analyses[uri] = a

    def publish(self, uri: str, a: Analysis) -> None:
        self.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(
                uri=uri,
                version=a.version,
                diagnostics=[to_lsp(d, a.lines, uri) for d in a.diagnostics],
            )
        )

    def schedule(self, uri: str) -> None:
        """(Re)start the debounce timer of ``uri``; during a compile, ask for another after it
        (a compile in its thread cannot be stopped, so none is started beside it)."""
        job = self.state.pending.get(uri)
        if job is not None and job.compiling:
            job.again = True
            return
        if job is not None and job.timer is not None:
            job.timer.cancel()
        job = _Job()
        self.state.pending[uri] = job
        job.timer = asyncio.ensure_future(self._compile_later(uri, job))

    async def _compile_later(self, uri: str, job: _Job) -> None:
        await asyncio.sleep(self.state.debounce_s)
        job.compiling = True
        while True:
            job.again = False
            doc = self.workspace.get_text_document(uri)
            text, version = doc.source, doc.version
            cached = self.state.analyses.get(uri)
            if cached is None or cached.version != version or cached.text != text:
                loop = asyncio.get_running_loop()
                path, enc, trees = self._path(uri), self._encoding(), self.state.trees
                cached = await loop.run_in_executor(
                    None,
                    functools.partial(
                        analyse_text,
                        text,
                        path=path,
                        version=version,
                        encoding=enc,
                        trees=trees,
                    ),
                )
            if not job.again:
                break
            await asyncio.sleep(self.state.debounce_s)  # edited meanwhile: compile the newest
        if self.state.pending.get(uri) is job:
            del self.state.pending[uri]
        if uri not in self.state.open:
            return  # closed meanwhile
        self._store(uri, cached)
        self.publish(uri, cached)

    def ref_at(self, uri: str, pos: types.Position) -> tuple[Analysis, Index, Ref] | None:
        a = self.analyse(uri)
        if a.index is None:
            return None
        line, col = a.lines.line_column_at(pos)
        ref = a.index.at(line, col)
        return None if ref is None else (a, a.index, ref)


def _location(uri: str, a: Analysis, span: object) -> types.Location:
    return types.Location(uri=uri, range=a.lines.range(span))  # type: ignore[arg-type]


def _attribute_key_at(a: Analysis, line: int, col: int) -> tuple[str, str] | None:
    """``(key, owner)`` when the position is on an attribute name."""
    from rgdsl.lang import ast

    if a.module is None:
        return None

    def hit(attrs: ast.AttrBlock | None, owner: str) -> tuple[str, str] | None:
        for attr in attrs.attrs if attrs else ():
            s = attr.key.span
            if s and s.line == line and s.column <= col <= (s.end_column or s.column):
                return attr.key.text, owner
        return None

    for item in a.module.items:
        if isinstance(item, ast.TypeDecl):
            found = hit(item.attrs, item.kind)
        elif isinstance(item, ast.RuleBlock):
            found = None
            for stmt in item.rhs.stmts:
                owner = "node" if isinstance(stmt, ast.NodeStmt) else "edge"
                found = found or hit(stmt.attrs, owner)
        else:
            continue
        if found:
            return found
    return None


def create_server() -> RgLanguageServer:
    """A new server with every feature registered (one per process, or per test)."""
    server = RgLanguageServer()

    @server.feature(types.INITIALIZE)
    def initialize(ls: RgLanguageServer, params: types.InitializeParams) -> None:
        opts = params.initialization_options
        if isinstance(opts, dict) and isinstance(opts.get("debounce_ms"), (int, float)):
            ls.state.debounce_s = max(0.0, float(opts["debounce_ms"])) / 1000

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    def did_open(ls: RgLanguageServer, params: types.DidOpenTextDocumentParams) -> None:
        uri = params.text_document.uri
        ls.state.open.add(uri)
        ls.publish(uri, ls.analyse(uri))

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(ls: RgLanguageServer, params: types.DidChangeTextDocumentParams) -> None:
        ls.schedule(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: RgLanguageServer, params: types.DidCloseTextDocumentParams) -> None:
        uri = params.text_document.uri
        ls.state.open.discard(uri)
        job = ls.state.pending.pop(uri, None)
        if job is not None and job.timer is not None and not job.compiling:
            job.timer.cancel()
        ls.state.analyses.pop(uri, None)
        ls.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(uri=uri, diagnostics=[])
        )

    @server.feature(types.TEXT_DOCUMENT_HOVER)
    def hover(ls: RgLanguageServer, params: types.HoverParams) -> types.Hover | None:
        found = ls.ref_at(params.text_document.uri, params.position)
        if found is None:
            a = ls.analyse(params.text_document.uri)
            key = _attribute_key_at(a, *a.lines.line_column_at(params.position))
            text = attribute_hover(*key) if key else None
            if text is None:
                return None
            return types.Hover(
                contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text)
            )
        a, index, ref = found
        text = hover_text(a, index, ref, ls.state.counts)
        if text is None:
            return None
        return types.Hover(
            contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text),
            range=a.lines.range(ref.span),
        )

    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    def definition(ls: RgLanguageServer, params: types.DefinitionParams) -> types.Location | None:
        found = ls.ref_at(params.text_document.uri, params.position)
        if found is None:
            return None
        a, index, ref = found
        target = index.definition(ref)
        return None if target is None else _location(params.text_document.uri, a, target.span)

    @server.feature(types.TEXT_DOCUMENT_REFERENCES)
    def references(
        ls: RgLanguageServer, params: types.ReferenceParams
    ) -> list[types.Location] | None:
        found = ls.ref_at(params.text_document.uri, params.position)
        if found is None:
            return None
        a, index, ref = found
        include = params.context.include_declaration
        return [
            _location(params.text_document.uri, a, r.span)
            for r in index.occurrences(ref)
            if include or not r.definition
        ]

    @server.feature(types.TEXT_DOCUMENT_PREPARE_RENAME)
    def prepare_rename(
        ls: RgLanguageServer, params: types.PrepareRenameParams
    ) -> types.Range | None:
        found = ls.ref_at(params.text_document.uri, params.position)
        if found is None:
            return None
        a, _, ref = found
        try:
            check_renamable(ref)
        except RenameRefused:
            return None
        return a.lines.range(ref.span)

    @server.feature(types.TEXT_DOCUMENT_RENAME, types.RenameOptions(prepare_provider=True))
    def rename(ls: RgLanguageServer, params: types.RenameParams) -> types.WorkspaceEdit | None:
        uri = params.text_document.uri
        if not ls.analyse(uri).parsed:
            raise RenameRefused("the file has syntax errors; fix them before renaming")
        found = ls.ref_at(uri, params.position)
        if found is None:
            return None
        a, index, ref = found
        spans = rename_spans(index, ref, params.new_name)
        edits = [types.TextEdit(range=a.lines.range(s), new_text=params.new_name) for s in spans]
        return types.WorkspaceEdit(changes={uri: edits})

    @server.feature(
        types.TEXT_DOCUMENT_COMPLETION,
        types.CompletionOptions(trigger_characters=[":", ">", " ", "{", ","]),
    )
    def completion(ls: RgLanguageServer, params: types.CompletionParams) -> types.CompletionList:
        uri = params.text_document.uri
        a = ls.analyse(uri)
        items = complete(a.text, a.lines.offset_at(params.position), a.index)
        return types.CompletionList(is_incomplete=False, items=items)

    @server.feature(
        types.TEXT_DOCUMENT_CODE_ACTION,
        types.CodeActionOptions(code_action_kinds=[types.CodeActionKind.QuickFix]),
    )
    def code_action(ls: RgLanguageServer, params: types.CodeActionParams) -> list[types.CodeAction]:
        uri = params.text_document.uri
        a = ls.analyse(uri)
        lo = (params.range.start.line, params.range.start.character)
        hi = (params.range.end.line, params.range.end.character)
        out = []
        for d in a.diagnostics:
            lsp_diag = to_lsp(d, a.lines, uri)
            r = lsp_diag.range
            if (r.end.line, r.end.character) < lo or (r.start.line, r.start.character) > hi:
                continue
            for fix in fixes_for(a, d):
                edits = [
                    types.TextEdit(
                        range=types.Range(
                            start=a.lines.position_at(e.start), end=a.lines.position_at(e.end)
                        ),
                        new_text=e.text,
                    )
                    for e in fix.edits
                ]
                out.append(
                    types.CodeAction(
                        title=fix.title,
                        kind=types.CodeActionKind.QuickFix,
                        diagnostics=[lsp_diag],
                        is_preferred=fix.preferred or None,
                        edit=types.WorkspaceEdit(changes={uri: edits}),
                    )
                )
        return out

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    def symbols(
        ls: RgLanguageServer, params: types.DocumentSymbolParams
    ) -> list[types.DocumentSymbol]:
        a = ls.analyse(params.text_document.uri)
        if a.index is None:
            return []
        return document_symbols(a, a.index)

    @server.feature(types.TEXT_DOCUMENT_FORMATTING)
    def formatting(
        ls: RgLanguageServer, params: types.DocumentFormattingParams
    ) -> list[types.TextEdit] | None:
        from rgdsl.lang.fmt import format_text

        a = ls.analyse(params.text_document.uri)
        try:
            out = format_text(a.text, path=a.path)
        except RgError as err:
            ls.window_log_message(
                types.LogMessageParams(
                    type=types.MessageType.Warning, message=f"rgc fmt: not formatted: {err}"
                )
            )
            return None
        if out == a.text:
            return []
        end = a.lines.position_at(len(a.text))
        whole = types.Range(start=types.Position(line=0, character=0), end=end)
        return [types.TextEdit(range=whole, new_text=out)]

    return server


def main() -> None:
    """Serve over stdin/stdout until the client exits."""
    create_server().start_io()
