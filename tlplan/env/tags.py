"""Tag queries ``{tags: {key: value}}``, with osmnx's ``features_from_*`` semantics.

A value is a string (the tag must equal it), a list of strings (any of
them), or ``true`` (the key must be present).  A query with several keys
matches a feature that satisfies *any* of them, as osmnx's does.
"""

from __future__ import annotations

from typing import Protocol

from tlplan.specs import TagQuery

__all__ = ["TagQuery", "Tags", "matches", "query_keys"]


class Tags(Protocol):
    """A feature's tags as they are read: a dict, or osmium's ``TagList``."""

    def get(self, key: str, /) -> str | None: ...


def matches(tags: Tags, query: TagQuery) -> bool:
    """Whether a feature with ``tags`` satisfies ``query``."""
    for key, wanted in query.items():
        value = tags.get(key)
        if value is None:
            continue
        if wanted is True or value == wanted or (isinstance(wanted, list) and value in wanted):
            return True
    return False


def query_keys(queries: list[TagQuery]) -> set[str]:
    """Every tag key some query looks at (to skip untagged features quickly)."""
    return {key for query in queries for key in query}
