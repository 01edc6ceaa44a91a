"""Replays: keep the full trace of one lane replication and watch it in a browser or a notebook.

:mod:`~swarmsearch.replay.traces` traces a replication again through the engine and keeps it in
``trace_<K>.npz``; :mod:`~swarmsearch.replay.page` turns a trace into one self-contained HTML
page (``replay_template.html`` beside it) and ``replay(result_or_dir, k)`` into an object that a
notebook shows inline. ``swarmsearch view`` is in :mod:`swarmsearch.cli.view`. See docs/replay.md.
"""

from .page import PAGE_EVERY_S, QUANTUM_M, Replay, _decimate, encode, render, replay, write_page
from .traces import (
    FORMAT,
    FORMAT_VERSION,
    TRACE_GLOB,
    TraceError,
    find_traces,
    load_trace,
    save_trace,
    trace,
    trace_path,
    write_trace,
)

__all__ = [
    "_decimate", "PAGE_EVERY_S", "QUANTUM_M", "Replay", "encode", "render", "replay", "write_page", "FORMAT", "FORMAT_VERSION",
    "TRACE_GLOB", "TraceError", "find_traces", "load_trace", "save_trace", "trace", "trace_path", "write_trace",
]
