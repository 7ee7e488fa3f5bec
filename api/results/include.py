"""``?include=``: the part of a result document a client asks for.

``include`` is a comma-separated list of dotted paths into the document (``raos.heave``,
``added_resistance``, ``added_resistance.methods.combined``, ``hydrostatics.gm_t``). The answer
keeps the nesting of the whole document with only those members; ``raos.speed``,
``raos.heading_deg`` and ``raos.omega`` (the axes of every [s][h][w] array) always come along
when the document has them. An unknown path is a 422 naming the parameter and the allowed names.
"""
from __future__ import annotations

from typing import Any

from api.problems import Problem

#: Members of ``raos`` included with any selection: the coordinates of the [s][h][w] arrays.
AXES_ALWAYS = ("raos.speed", "raos.heading_deg", "raos.omega")


def parse(raw: str | None) -> list[str] | None:
    """The paths of an ``include`` parameter (None: the whole document)."""
    if raw is None:
        return None
    paths = [part.strip() for part in raw.split(",") if part.strip()]
    return paths or None


def allowed(skeleton: dict[str, Any], depth: int = 2) -> list[str]:
    """The names a client may include, to ``depth`` levels (deeper paths work as well)."""
    out: list[str] = []

    def visit(value: Any, prefix: str, level: int) -> None:
        if not isinstance(value, dict) or level > depth or (len(value) == 1 and "$array" in value):
            return
        for key, item in value.items():
            name = f"{prefix}.{key}" if prefix else str(key)
            out.append(name)
            visit(item, name, level + 1)

    visit(skeleton, "", 1)
    return out


def _lookup(skeleton: dict[str, Any], path: str) -> tuple[bool, Any]:
    value: Any = skeleton
    for key in path.split("."):
        if not isinstance(value, dict) or key not in value or (len(value) == 1 and "$array" in value):
            return False, None
        value = value[key]
    return True, value


def select(skeleton: dict[str, Any], paths: list[str]) -> dict[str, Any]:
    """The skeleton with only ``paths`` (and the raos axes), nesting and key order kept."""
    unknown = [p for p in paths if not _lookup(skeleton, p)[0]]
    if unknown:
        names = allowed(skeleton)
        raise Problem(422, f"include: no member {', '.join(repr(p) for p in unknown)} in this result; "
                      f"allowed: {', '.join(names)} (or a deeper dotted path)", slug="invalid-include",
                      title="Invalid request", allowed=names,
                      errors=[{"parameter": "include", "in": "query", "detail": f"unknown result member {p!r}"} for p in unknown])
    wanted = list(paths) + [p for p in AXES_ALWAYS if _lookup(skeleton, p)[0]]
    return _prune(skeleton, [p.split(".") for p in wanted])


def _prune(value: dict[str, Any], paths: list[list[str]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, item in value.items():
        below = [p[1:] for p in paths if p[0] == key]
        if not below:
            continue
        out[key] = item if any(not p for p in below) else _prune(item, [p for p in below if p])
    return out
