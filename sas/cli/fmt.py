"""``sas fmt FILE...``: rewrite schema files in canonical form (see sas.language.printer).

Comments are kept; the rewrite is atomic and idempotent, and is refused if the canonical text
would not parse back to the same statements (a safety net against printer bugs). With
``--check`` nothing is written: exit status 1 lists the files that are not canonical. A file
that cannot be read (missing, a folder, not UTF-8) is reported and the others are formatted;
the exit status is then 2. A symbolic link is kept: the file it leads to is formatted.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from sas.errors import InputError, SasError, escape_controls
from sas.io.atomic import write_atomic
from sas.language.errors import SchemaSyntaxError
from sas.language.printer import format_file


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "fmt",
        help="rewrite .schema files in canonical form",
        description="Rewrite .schema files in canonical form, keeping comments.",
    )
    parser.add_argument("files", nargs="+", metavar="FILE", help=".schema file to format")
    parser.add_argument(
        "--check", action="store_true", help="only report files that are not canonical"
    )
    parser.set_defaults(handler=run)


def canonical_text(text: str, file: str) -> str:
    """The canonical form of ``text``; SasError if it would change the statements."""
    from sas.language.parser import parse_text

    tree = parse_text(text, file)
    formatted = format_file(tree)
    if parse_text(formatted, file).statements != tree.statements:
        raise SasError(f"{file}: internal error: canonical form changes the file's meaning")
    return formatted


def run(args: argparse.Namespace) -> int:
    from sas.language.source import read_source

    status = 0
    unreadable = False
    for file in args.files:
        try:
            text = read_source(file)
        except InputError as error:
            print(f"sas fmt: error: {escape_controls(str(error))}", file=sys.stderr)
            unreadable = True
            continue
        try:
            formatted = canonical_text(text, file)
        except SchemaSyntaxError as error:
            print(error)
            status = 1
            continue
        if formatted == text:
            continue
        if args.check:
            print(f"{file}: not in canonical form")
            status = 1
        else:
            write_atomic(file, formatted)
            print(f"{file}: formatted")
    return 2 if unreadable else status
