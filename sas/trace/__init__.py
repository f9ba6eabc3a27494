"""JSON Lines traces of executive runs, and their exact replay without the world."""

from sas.trace.replay import ReplayWorld, Trace, TraceMismatchError, load_trace
from sas.trace.writer import TraceWriter, trace_header

__all__ = [
    "ReplayWorld",
    "Trace",
    "TraceMismatchError",
    "TraceWriter",
    "load_trace",
    "trace_header",
]
