"""The canonical text of schema-language trees, used by ``sas fmt``, ``sas show`` and messages.

Canonical form: terms without spaces (``subtask(A,take,O)``, as the paper writes Eq. (3)),
``, `` between the parts of a statement, one body item per line indented by four spaces, a leaf's
``<>`` on one line, conditions with ``&``/``|`` surrounded by spaces and only the parentheses the
precedence ``! > & > |`` needs (plus those that keep a nested ``&`` or ``|`` a separate node).
Comments keep their text; a comment that was inside a statement moves to the line before it.
Printing then parsing gives back an equal tree, and formatting is idempotent.
"""

from __future__ import annotations

from sas.language.ast import (
    And,
    ArmsDecl,
    Atom,
    BodyItem,
    Comment,
    Condition,
    Const,
    Done,
    Include,
    Not,
    ObjectsDecl,
    Or,
    Primitive,
    Schema,
    SchemaFile,
    Statement,
    Str,
    Term,
    TrueCond,
    Var,
)

INDENT = "    "


def string_literal(value: str) -> str:
    """``value`` as a double-quoted literal (``\\`` and ``"`` escaped)."""
    return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'


def term_str(term: Term) -> str:
    """Canonical text of a term, e.g. ``subtask(left,take,tomato)``."""
    if isinstance(term, Var | Const):
        return term.name
    if isinstance(term, Str):
        return string_literal(term.value)
    return term.functor + "(" + ",".join(term_str(arg) for arg in term.args) + ")"


def condition_str(condition: Condition) -> str:
    """Canonical text of a releaser or postcondition, e.g. ``O.used & A.hand.free``."""
    if isinstance(condition, TrueCond):
        return "true"
    if isinstance(condition, Atom):
        return ".".join(part.name for part in condition.parts)
    if isinstance(condition, Done):
        return f"done({term_str(condition.task)})"
    if isinstance(condition, Not):
        operand = condition.operand
        text = condition_str(operand)
        return "!" + (f"({text})" if isinstance(operand, And | Or) else text)
    if isinstance(condition, And):
        return " & ".join(_operand(op, (And, Or)) for op in condition.operands)
    return " | ".join(_operand(op, (Or,)) for op in condition.operands)


def _operand(condition: Condition, bracketed: tuple[type, ...]) -> str:
    text = condition_str(condition)
    return f"({text})" if isinstance(condition, bracketed) else text


def body_item_str(item: BodyItem) -> str:
    """``(Task, Releaser)``."""
    return f"({term_str(item.task)}, {condition_str(item.releaser)})"


def statement_str(statement: Statement) -> str:
    """Canonical text of one statement, with its final ``.`` (several lines for a body)."""
    if isinstance(statement, Include):
        return f"include {string_literal(statement.path)}."
    if isinstance(statement, ArmsDecl):
        return "arms " + ", ".join(statement.names) + "."
    if isinstance(statement, ObjectsDecl):
        return "objects " + ", ".join(statement.names) + "."
    if isinstance(statement, Primitive):
        return (
            f"primitive({term_str(statement.task)}, {statement.kind.value}, "
            f"{term_str(statement.arm)}, {term_str(statement.target)}, "
            f"{string_literal(statement.ref)})."
        )
    return _schema_str(statement)


def _schema_str(schema: Schema) -> str:
    tail = condition_str(schema.postcondition)
    if schema.uses:
        tail += ", uses(" + ",".join(term_str(term) for term in schema.uses) + ")"
    head = term_str(schema.head)
    if not schema.body:
        return f"schema({head}, <>, {tail})."
    items = ",\n".join(INDENT + body_item_str(item) for item in schema.body)
    return f"schema({head}, <\n{items}\n>, {tail})."


def _comment_str(comment: Comment) -> str:
    return "%" + comment.text


def format_file(tree: SchemaFile) -> str:
    """The canonical text of a whole file, comments included, ending with one newline.

    Layout kept from the source: one blank line where the source had at least one between two
    statements or comments; a comment on a statement's last line stays at its end.
    """
    chunks: list[tuple[int, int, list[str]]] = []  # (first line, last line, printed lines)
    comments = sorted(
        tree.comments, key=lambda c: (c.span.line, c.span.column) if c.span else (0, 0)
    )
    position = 0
    for statement in tree.statements:
        span = statement.span
        first = span.line if span else 0
        last = span.end_line if span else 0
        before: list[str] = []
        while position < len(comments) and _line(comments[position]) < first:
            comment_line = _line(comments[position])
            chunks.append((comment_line, comment_line, [_comment_str(comments[position])]))
            position += 1
        while position < len(comments) and _line(comments[position]) < last:
            before.append(_comment_str(comments[position]))
            position += 1
        lines = before + statement_str(statement).split("\n")
        while position < len(comments) and _line(comments[position]) == last:
            lines[-1] += "  " + _comment_str(comments[position])
            position += 1
        chunks.append((first, last, lines))
    for comment in comments[position:]:
        chunks.append((_line(comment), _line(comment), [_comment_str(comment)]))
    output: list[str] = []
    previous_last: int | None = None
    for first, last, lines in chunks:
        if previous_last is not None and first - previous_last > 1:
            output.append("")
        output.extend(lines)
        previous_last = last
    return "\n".join(output) + "\n" if output else ""


def _line(comment: Comment) -> int:
    return comment.span.line if comment.span else 0
