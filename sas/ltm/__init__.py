"""The Long Term Memory: loading, unification, lookup of methods and static checks."""

from sas.language.printer import term_str
from sas.ltm.checked import load_ltm, ltm_from_text
from sas.ltm.diagnostics import Diagnostic, SchemaCheckError, Severity
from sas.ltm.repository import LTM, Method
from sas.ltm.unify import ground_atom, substitute, unify

__all__ = [
    "LTM",
    "Diagnostic",
    "Method",
    "SchemaCheckError",
    "Severity",
    "ground_atom",
    "load_ltm",
    "ltm_from_text",
    "substitute",
    "term_str",
    "unify",
]
