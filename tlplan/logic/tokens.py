"""The cursor both hand-written parsers (formulas, HOA) walk their tokens with."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Generic, TypeVar

T = TypeVar("T")


class TokenCursor(Generic[T]):
    """A position in a token list that always ends with an end-of-input token."""

    def __init__(self, tokens: Sequence[T]):
        self.tokens = tokens
        self.pos = 0

    @property
    def peek(self) -> T:
        return self.tokens[self.pos]

    def advance(self) -> T:
        token = self.tokens[self.pos]
        self.pos += 1
        return token
