"""Parse ``.schema`` text into the AST of :mod:`sas.language.ast` in one pass.

The grammar is ``grammar/schema.lark`` (LALR). Lark calls :class:`_AstBuilder` while it parses
(an inline transformer), so no parse tree is built and no Lark object leaks past this module.
The builder also:

* refuses keywords used as names (the contextual lexer would otherwise read ``done`` as a name
  where only names are allowed);
* limits nesting (parentheses of terms and conditions plus chains of ``!``) to
  :data:`MAX_NESTING` levels, so later recursive passes can never overflow the stack;
* collects ``%`` comments for ``sas fmt``.

Every failure is a :class:`~sas.language.errors.SchemaSyntaxError` with file, line, column, the
expected tokens and the source line.
"""

from __future__ import annotations

import functools
import threading
from pathlib import Path
from typing import Any

from lark import Lark, Token, UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.lexer import PatternStr

from sas.language.ast import (
    And,
    ArmsDecl,
    Atom,
    BodyItem,
    Comment,
    Compound,
    Condition,
    Const,
    Done,
    Include,
    Not,
    ObjectsDecl,
    Or,
    Primitive,
    PrimitiveKind,
    Schema,
    SchemaFile,
    Span,
    Statement,
    Str,
    Term,
    TrueCond,
    Var,
)
from sas.language.errors import SchemaSyntaxError
from sas.language.source import end_position, read_source, source_line, through_final_dot
from sas.resources import grammar_text

#: Words of the language that cannot be used as names (constants or functors). The kind
#: ``pair`` (a learned two-arm leaf) came later and stays a name elsewhere, so files that name a
#: task ``pair(...)`` keep working: only a primitive's kind can be a kind.
KEYWORDS: frozenset[str] = frozenset(
    {"schema", "include", "arms", "objects", "primitive", "true", "done", "uses"}
    | {kind.value for kind in PrimitiveKind if kind is not PrimitiveKind.PAIR}
)

#: Deepest nesting of parentheses and negations accepted in one statement.
MAX_NESTING = 64

#: How the regular-expression terminals read in an error message.
_TERMINAL_WORDS = {
    "NAME": "a name",
    "VAR": "a Variable",
    "INT": "a number",
    "STRING": 'a "string"',
    "KIND": "a primitive kind (foa, noa, grasp, release, pair)",
    "$END": "end of file",
}


class _LocatedProblem(Exception):
    """Raised inside the builder; :class:`SchemaParser` turns it into a SchemaSyntaxError."""

    def __init__(self, message: str, line: int, column: int) -> None:
        super().__init__(message)
        self.message = message
        self.line = line
        self.column = column


def _unquote(literal: str) -> str:
    return literal[1:-1].replace('\\"', '"').replace("\\\\", "\\")


class _AstBuilder:
    """Lark callbacks: one method per rule alias (children list) or terminal (token)."""

    def __init__(self) -> None:
        self.file = "<string>"
        self.comments: list[Comment] = []
        self._open = 0  # parentheses open
        self._negations = 0  # '!' read but not yet reduced into a negation

    def reset(self, file: str) -> None:
        self.file = file
        self.comments = []
        self._open = 0
        self._negations = 0

    def _span(self, token: Token) -> Span:
        return Span(
            self.file,
            token.line,  # type: ignore[arg-type]
            token.column,  # type: ignore[arg-type]
            token.end_line,  # type: ignore[arg-type]
            token.end_column - 1,  # type: ignore[operator]
        )

    def _join(self, first: Span | None, last: Span | None) -> Span | None:
        if first is None or last is None:
            return first or last
        return Span(self.file, first.line, first.column, last.end_line, last.end_column)

    def _name(self, token: Token) -> str:
        """The text of a NAME token; keywords are refused (the contextual lexer lets them in)."""
        if token.value in KEYWORDS:
            raise _LocatedProblem(
                f"'{token.value}' is a keyword and cannot be used as a name",
                token.line or 1,
                token.column or 1,
            )
        return token.value

    def _too_deep(self, token: Token) -> None:
        if self._open + self._negations > MAX_NESTING:
            raise _LocatedProblem(
                f"nesting deeper than {MAX_NESTING} levels", token.line or 1, token.column or 1
            )

    # ------------------------------------------------------------------ terminal callbacks
    # Nesting = open parentheses + '!' not yet reduced into a negation; both are known when
    # the token is read, before any recursive structure exists.
    def BANG(self, token: Token) -> Token:
        self._negations += 1
        self._too_deep(token)
        return token

    def LPAR(self, token: Token) -> Token:
        self._open += 1
        self._too_deep(token)
        return token

    def RPAR(self, token: Token) -> Token:
        self._open -= 1
        return token

    def COMMENT(self, token: Token) -> Token:
        self.comments.append(Comment(token.value[1:].rstrip(), self._span(token)))
        return token

    # ---------------------------------------------------------------------- rule callbacks
    def start(self, children: list[Statement]) -> tuple[Statement, ...]:
        return tuple(children)

    def task_text(self, children: list[Any]) -> Term:
        return self._term(children[0])

    def include(self, children: list[Token]) -> Include:
        keyword, path = children
        return Include(_unquote(path.value), self._join(self._span(keyword), self._span(path)))

    def arms(self, children: list[Token]) -> ArmsDecl:
        names = tuple(self._name(token) for token in children[1:])
        return ArmsDecl(names, self._join(self._span(children[0]), self._span(children[-1])))

    def objects(self, children: list[Token]) -> ObjectsDecl:
        names = tuple(self._name(token) for token in children[1:])
        return ObjectsDecl(names, self._join(self._span(children[0]), self._span(children[-1])))

    def schema(self, children: list[Any]) -> Schema:
        keyword, head, body, postcondition, uses, closing = children
        return Schema(
            self._term(head),  # type: ignore[arg-type]
            body,
            postcondition,
            uses or (),
            self._join(self._span(keyword), self._span(closing)),
        )

    def primitive(self, children: list[Any]) -> Primitive:
        keyword, task, kind, arm, target, ref, closing = children
        return Primitive(
            self._term(task),
            PrimitiveKind(kind.value),
            self._term(arm),
            self._term(target),
            _unquote(ref.value),
            self._join(self._span(keyword), self._span(closing)),
        )

    def body(self, children: list[BodyItem | None]) -> tuple[BodyItem, ...]:
        return tuple(item for item in children if item is not None)

    def body_item(self, children: list[Any]) -> BodyItem:
        opening, task, releaser, closing = children
        return BodyItem(
            self._term(task), releaser, self._join(self._span(opening), self._span(closing))
        )

    def uses(self, children: list[Any]) -> tuple[Term, ...]:
        return tuple(self._term(child) for child in children[1:])

    def _term(self, node: Token | Term) -> Term:
        """A term from a child: single tokens arrive unwrapped (the grammar does not wrap them,
        which saves a reduction per leaf). Hot path: written for speed."""
        if type(node) is not Token:
            return node  # type: ignore[return-value]
        span = Span(self.file, node.line, node.column, node.end_line, node.end_column - 1)  # type: ignore[arg-type, operator]
        kind = node.type
        if kind == "VAR":
            return Var(node.value, span)
        if kind == "STRING":
            return Str(_unquote(node.value), span)
        return Const(self._name(node) if kind == "NAME" else node.value, span)

    def compound(self, children: list[Any]) -> Compound:
        functor, *args, closing = children
        return Compound(
            self._name(functor),
            tuple([self._term(arg) for arg in args]),
            self._join(self._span(functor), self._span(closing)),
        )

    def disjunction(self, children: list[Condition]) -> Or:
        return Or(tuple(children), self._join(children[0].span, children[-1].span))

    def conjunction(self, children: list[Condition]) -> And:
        return And(tuple(children), self._join(children[0].span, children[-1].span))

    def negation(self, children: list[Any]) -> Not:
        bang, operand = children
        self._negations -= 1
        return Not(operand, self._join(self._span(bang), operand.span))

    def true_(self, children: list[Token]) -> TrueCond:
        return TrueCond(self._span(children[0]))

    def done(self, children: list[Any]) -> Done:
        keyword, task, closing = children
        return Done(self._term(task), self._join(self._span(keyword), self._span(closing)))

    def parenthesised(self, children: list[Any]) -> Condition:
        condition: Condition = children[0]
        return condition

    def atom(self, children: list[Token]) -> Atom:
        file = self.file
        parts: list[Var | Const] = []
        for token in children:
            span = Span(file, token.line, token.column, token.end_line, token.end_column - 1)  # type: ignore[arg-type, operator]
            if token.type == "VAR":
                parts.append(Var(token.value, span))
            else:
                parts.append(Const(self._name(token), span))
        return Atom(tuple(parts), self._join(parts[0].span, parts[-1].span))


class SchemaParser:
    """A reusable parser of ``.schema`` text (builds the LALR tables once).

    Parsing is serialised by a lock because the builder keeps per-parse state (file name,
    comments, nesting) that Lark's callbacks need.
    """

    def __init__(self) -> None:
        self._builder = _AstBuilder()
        self._lark = Lark(
            grammar_text(),
            parser="lalr",
            start=["start", "task_text"],
            transformer=self._builder,
            maybe_placeholders=True,
            lexer_callbacks={"COMMENT": self._builder.COMMENT},
        )
        self._lock = threading.Lock()

    def parse(self, text: str, file: str = "<string>") -> SchemaFile:
        """Parse ``text`` (read from ``file``, used in spans and messages) into a SchemaFile."""
        with self._lock:
            statements: tuple[Statement, ...] = self._parse(text, file, "start")
            comments = tuple(self._builder.comments)
        return SchemaFile(file, through_final_dot(statements, text), comments)

    def parse_task(self, text: str, file: str = "<task>") -> Term:
        """Parse a task written on its own, such as ``add(left,tomato)`` or ``pizza``."""
        with self._lock:
            task: Term = self._parse(text, file, "task_text")
            return task

    def _parse(self, text: str, file: str, start: str) -> Any:
        self._builder.reset(file)
        try:
            return self._lark.parse(text, start=start)
        except _LocatedProblem as problem:
            raise SchemaSyntaxError(
                problem.message,
                file,
                problem.line,
                problem.column,
                source_line(text, problem.line),
            ) from None
        except UnexpectedInput as error:
            raise self._syntax_error(error, text, file) from None

    def _describe(self, terminal: str) -> str:
        if terminal in _TERMINAL_WORDS:
            return _TERMINAL_WORDS[terminal]
        try:
            pattern = self._lark.get_terminal(terminal).pattern
        except KeyError:
            return terminal
        if isinstance(pattern, PatternStr):
            return f"'{pattern.value}'"
        return terminal

    def _syntax_error(self, error: UnexpectedInput, text: str, file: str) -> SchemaSyntaxError:
        expected: set[str] = set()
        hint = ""
        if isinstance(error, UnexpectedToken):
            # accepts() replays the parser for each terminal: exact, unlike the LALR state's
            # lookahead set, which merges states (default reductions).
            parser = error.interactive_parser
            expected = set(parser.accepts()) if parser is not None else set(error.expected)
            token = error.token
            if token.type == "VAR" and "NAME" in expected and "VAR" not in expected:
                hint = " (tasks, functors and constants start with a lowercase letter)"
            if token.type == "$END":
                line, column = end_position(text.rstrip())
                what = "end of file"
            else:
                line, column = token.line or 1, token.column or 1
                what = f"'{token.value}'"
        elif isinstance(error, UnexpectedCharacters):
            expected = set(error.allowed or ())
            line, column = error.line, error.column
            position = error.pos_in_stream or 0
            what = f"character {text[position : position + 1]!r}"
        else:
            line, column = end_position(text)
            what = "end of file"
        expected.discard("WS")
        expected.discard("COMMENT")
        words = tuple(sorted({self._describe(name) for name in expected}))
        message = f"unexpected {what}"
        if words:
            message += "; expected " + (
                words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]
            )
        message += hint
        return SchemaSyntaxError(message, file, line, column, source_line(text, line), words)


@functools.cache
def default_parser() -> SchemaParser:
    """The process-wide parser (the LALR tables are built on first use)."""
    return SchemaParser()


def parse_text(text: str, file: str = "<string>") -> SchemaFile:
    """Parse schema-language ``text``; ``file`` names it in spans and messages."""
    return default_parser().parse(text, file)


def parse_task(text: str, file: str = "<task>") -> Term:
    """Parse a task on its own (``add(left,tomato)``); SchemaSyntaxError if it is not one."""
    return default_parser().parse_task(text, file)


def parse_file(path: str | Path) -> SchemaFile:
    """Read and parse one ``.schema`` file (its includes are not followed: see sas.ltm)."""
    return parse_text(read_source(path), str(path))
