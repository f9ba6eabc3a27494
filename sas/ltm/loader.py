"""Read ``.schema`` files and follow their includes, in file order.

``include "x.schema".`` is resolved relative to the including file. Each file is read once (a
second include of the same file, or an include cycle, is skipped), and its statements take the
include's place, so "file order" means a depth-first walk: an included file's schemata come
before the statements after the include.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from sas.errors import InputError
from sas.language.ast import Include, SchemaFile
from sas.language.errors import SchemaSyntaxError
from sas.language.parser import parse_text
from sas.language.source import read_source
from sas.ltm.diagnostics import Diagnostic, Severity, SourceLines, from_syntax_error


@dataclass
class LoadedFiles:
    """The parsed files in file order, their texts, and the problems met while loading."""

    files: list[SchemaFile] = field(default_factory=list)
    sources: dict[str, str] = field(default_factory=dict)
    diagnostics: list[Diagnostic] = field(default_factory=list)


#: Sources of at least this many characters are parsed and checked with the collector paused.
PAUSE_GC_FROM_CHARS = 128_000


@contextlib.contextmanager
def bulk_allocation(size_chars: int) -> Iterator[None]:
    """Pause Python's cyclic garbage collector while a large LTM (``size_chars`` of source, at
    least :data:`PAUSE_GC_FROM_CHARS`) is parsed and checked; a smaller one leaves it alone.

    A parse allocates millions of small acyclic objects (tokens, AST nodes, spans); each
    generation-2 collection would rescan all of them, which makes loading grow faster than
    linearly. The AST has no reference cycles, so nothing is lost by collecting afterwards. The
    pause is process-wide while it lasts, so it is kept to the loads where it pays: 0.66 MB of
    schemata load 1.47 times faster with it, 2 MB 1.58 times, 0.06 MB only 1.06 times
    (``docs/language.md``, *Speed*).
    """
    if size_chars < PAUSE_GC_FROM_CHARS or not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


def source_chars(paths: Sequence[str | Path]) -> int:
    """About how many characters the files ``paths`` hold, includes not counted (a file that
    cannot be read counts 0: loading it says why)."""
    total = 0
    for path in paths:
        with contextlib.suppress(OSError, ValueError):
            total += Path(path).stat().st_size
    return total


def load_files(paths: Sequence[str | Path]) -> LoadedFiles:
    """Parse ``paths`` and everything they include; problems become diagnostics."""
    loaded = LoadedFiles()
    seen: set[Path] = set()
    for path in paths:
        _load(Path(path), None, loaded, seen)
    return loaded


def load_text(text: str, file: str) -> LoadedFiles:
    """Parse ``text`` (named ``file``; includes relative to its folder) and its includes."""
    loaded = LoadedFiles()
    seen: set[Path] = set()
    with contextlib.suppress(OSError, RuntimeError, ValueError):  # a symlink loop: no file
        seen.add(Path(file).resolve())
    _parse_into(text, file, loaded, seen)
    return loaded


def _load(path: Path, include: Include | None, loaded: LoadedFiles, seen: set[Path]) -> None:
    try:
        try:
            resolved = path.resolve()
        except (OSError, RuntimeError, ValueError) as error:  # a NUL byte, a symlink loop
            raise InputError(f"cannot read {str(path)!r}: {error}") from error
        if resolved in seen:
            return
        seen.add(resolved)
        text = read_source(path)
    except SchemaSyntaxError as error:
        loaded.diagnostics.append(from_syntax_error(error))
        return
    except InputError as error:
        if include is None:
            raise
        lines = SourceLines(loaded.sources)
        loaded.diagnostics.append(lines.at(include.span, Severity.ERROR, str(error)))
        return
    _parse_into(text, str(path), loaded, seen)


def _parse_into(text: str, file: str, loaded: LoadedFiles, seen: set[Path]) -> None:
    loaded.sources[file] = text
    try:
        tree = parse_text(text, file)
    except SchemaSyntaxError as error:
        loaded.diagnostics.append(from_syntax_error(error))
        return
    folder = Path(file).parent
    start = 0
    for index, statement in enumerate(tree.statements):
        if isinstance(statement, Include):
            loaded.files.append(_part(tree, start, index))
            start = index + 1
            _load(folder / statement.path, statement, loaded, seen)
    loaded.files.append(_part(tree, start, len(tree.statements)))


def _part(tree: SchemaFile, start: int, stop: int) -> SchemaFile:
    """Statements ``start:stop`` of ``tree``: the stretch between two includes."""
    return SchemaFile(tree.path, tree.statements[start:stop], ())
