"""The JSON text of a plan as ``tlplan solve`` prints it (the document is :meth:`tlplan.Plan.to_dict`).

The layout (keys in this order) is documented in ``docs/output.md``; everything
but the fields listed in :data:`TIMING_FIELDS` is byte-identical run after run.
"""

from __future__ import annotations

import json
from typing import Any

#: ``stats`` fields that measure time (and memory) and so differ between runs.
TIMING_FIELDS = ("runtime_s", "precompute_s", "load_s", "automaton_s", "jit_s", "peak_rss_mb")


#: A list or object whose one-line form fits in this many characters stays on one line.
INLINE_WIDTH = 100


def dumps(doc: Any) -> str:
    """Serialise a document deterministically: fixed key order, no NaN, indented by 2,
    with every list or object that fits on one line kept on one line (so a
    trajectory is one entry per line).

    >>> print(dumps({"cost": {"total": 3.0}, "trajectory": [[0, 0], [0, 1]]}), end="")
    {"cost": {"total": 3.0}, "trajectory": [[0, 0], [0, 1]]}
    """
    return _dumps(doc, 0) + "\n"


def _dumps(value: Any, depth: int) -> str:
    flat = json.dumps(value, allow_nan=False)
    if len(flat) + 2 * depth <= INLINE_WIDTH or not isinstance(value, (dict, list)) or not value:
        return flat
    pad, inner = "  " * depth, "  " * (depth + 1)
    if isinstance(value, dict):
        items = [f"{inner}{json.dumps(k)}: {_dumps(v, depth + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + f"\n{pad}}}"
    items = [f"{inner}{_dumps(v, depth + 1)}" for v in value]
    return "[\n" + ",\n".join(items) + f"\n{pad}]"


def limit_document(
    name: str,
    limit: str,
    heuristic: str | None,
    engine: str | None,
    gamma: float | None,
    lam: float | None,
    peak_rss_mb: float | None = None,
) -> dict:
    """The document of a run stopped by ``limit`` before its search had statistics
    (``time`` or ``memory`` while loading or building automata, ``states``)."""
    doc: dict[str, Any] = {
        "problem": name,
        "status": "limit",
        "heuristic": heuristic,
        "engine": engine,
        "gamma": gamma,
        "lambda": lam,
        "limit": limit,
        "cost": None,
        "trajectory": [],
        "relaxations": [],
        "spec_word": [],
        "robot_word": [],
        "stats": {},
    }
    if peak_rss_mb is not None:
        doc["stats"]["peak_rss_mb"] = round(peak_rss_mb, 1)
    return doc
