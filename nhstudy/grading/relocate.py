"""Problems found while checking a claim that grading assembled, reported where the user wrote them.

A question's check is a claim whose answer slot is filled in by grading: the claim mapping is a new
dict, so a problem the claim validation finds in it would have no line and a path such as
``__claim__[0].equals``. :class:`Relocated` maps that mapping back to the file's own (the
question's ``check`` in the assignment, the ``answers`` entry in a submission) and rewrites the path.
"""
from __future__ import annotations

from ..core.errors import Problems

__all__ = ["Relocated", "CLAIM_KEY"]

CLAIM_KEY = "__claim__"
_PREFIX = f"{CLAIM_KEY}[0]"


class Relocated(Problems):
    """``aliases``: {id(made-up mapping): (file's mapping, {made-up key: file's key}, (container, key)
    whose line stands for any other key)}; ``paths``: [(made-up path prefix, file's path prefix)],
    the first match wins."""

    def __init__(self, doc, aliases: dict, paths: list):
        super().__init__(doc)
        self.aliases = aliases
        self.paths = paths

    def add(self, path: str, message: str, container=None, key=None):
        alias = self.aliases.get(id(container)) if container is not None else None
        if alias is not None:
            target, keys, fallback = alias
            container, key = (target, keys[key]) if key in keys else fallback
        for made, real in self.paths:
            if path == made or path.startswith(made + ".") or path.startswith(made + "["):
                path = real + path[len(made):]
                break
        super().add(path, message, container, key)
