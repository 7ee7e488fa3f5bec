"""``POST /v1/lookup-tables/{id}/query``: the body's arrays checked with numpy, the table interpolated.

Field names and their metocean aliases (Copernicus Marine, ERA5): ``hs`` (``VHM0``, ``swh``),
``tp`` (``VTPK``, ``pp1d``), ``wave_from_deg`` (``VMDR``, ``mwd``). The direction is either
``heading_deg`` (beta, 180 = head seas) or ``course_deg`` + ``wave_from_deg``
(:func:`solver.lookup.heading_from_course`). Every bad input is a 422 problem naming the field
and, for values, the first bad index (``/hs/17``); nothing is computed before all are checked.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import orjson

from api.lookups.schemas import MAX_QUERY_POINTS
from api.problems import Problem
from solver.lookup import KNOT, OutsideGrid, Table, heading_from_course

ALIASES = {"VHM0": "hs", "swh": "hs", "VTPK": "tp", "pp1d": "tp", "VMDR": "wave_from_deg", "mwd": "wave_from_deg"}
ARRAYS = ("speed", "speed_kn", "hs", "tp", "heading_deg", "course_deg", "wave_from_deg", "power")
OTHER = ("method", "extrapolate")


def _invalid(pointer: str, detail: str) -> Problem:
    return Problem(422, detail, slug="invalid-query", title="Invalid query", errors=[{"pointer": pointer, "detail": detail}])


def _array(name: str, value: Any) -> np.ndarray:
    if not isinstance(value, list):
        raise _invalid(f"/{name}", f"{name} must be an array of numbers")
    arr = np.asarray(value) if value else np.zeros(0)
    if arr.ndim != 1 or arr.dtype.kind not in "iuf":  # strings, booleans, nulls, nested lists
        bad = next(i for i, v in enumerate(value)
                   if isinstance(v, bool) or not isinstance(v, (int, float)))
        raise _invalid(f"/{name}/{bad}", f"{name}[{bad}] must be a number, got {value[bad]!r}")
    arr = arr.astype(float)
    finite = np.isfinite(arr)
    if not finite.all():
        bad = int(np.argmin(finite))
        raise _invalid(f"/{name}/{bad}", f"{name}[{bad}] is not a finite number")
    return arr


@dataclass
class Points:
    """The checked query: SI arrays of equal length."""

    speed: np.ndarray
    hs: np.ndarray
    tp: np.ndarray
    heading_deg: np.ndarray
    power: np.ndarray | None
    method: str | None
    clamp: bool


def parse(body: Any) -> Points:
    """The :class:`Points` of a query body, or a 422 :class:`Problem` naming the field (and index)."""
    if not isinstance(body, dict):
        raise _invalid("", "the query body must be a JSON object of equal-length arrays")
    given: dict[str, Any] = {}
    for key, value in body.items():
        name = ALIASES.get(key, key)
        if name not in ARRAYS and name not in OTHER:
            raise _invalid(f"/{key}", f"unknown field {key!r}; the fields are {', '.join(ARRAYS + OTHER)} "
                           f"(aliases {', '.join(ALIASES)})")
        if name in given:
            raise _invalid(f"/{key}", f"{key} repeats {name}: give each quantity once")
        given[name] = (key, value)
    method = given.pop("method", (None, None))[1]
    if method is not None and not isinstance(method, str):
        raise _invalid("/method", "method must be a string")
    extrapolate = given.pop("extrapolate", (None, "error"))[1]
    if extrapolate not in ("error", "clamp"):
        raise _invalid("/extrapolate", "extrapolate must be 'error' or 'clamp'")
    arrays = {name: _array(key, value) for name, (key, value) in given.items()}
    keys = {name: key for name, (key, _) in given.items()}
    for need, alternatives in (("speed", ("speed", "speed_kn")), ("hs", ("hs",)), ("tp", ("tp",))):
        if not any(a in arrays for a in alternatives):
            raise _invalid(f"/{need}", f"{' or '.join(alternatives)} is required")
    if "speed" in arrays and "speed_kn" in arrays:
        raise _invalid("/speed_kn", "give the speed one way only: speed (m/s) or speed_kn")
    direct = "heading_deg" in arrays
    metocean = [n for n in ("course_deg", "wave_from_deg") if n in arrays]
    if direct == bool(metocean) or (metocean and len(metocean) != 2):
        raise _invalid("/heading_deg", "give heading_deg, or course_deg together with wave_from_deg (not both ways)")
    n = len(next(iter(arrays.values())))
    first = next(iter(arrays))
    for name, arr in arrays.items():
        if arr.size != n:
            raise _invalid(f"/{keys[name]}", f"{keys[name]} has {arr.size} items, {keys[first]} has {n}: "
                           "the arrays must have equal lengths")
    if n == 0:
        raise _invalid(f"/{keys[first]}", "the arrays are empty: give at least one point")
    if n > MAX_QUERY_POINTS:
        raise _invalid(f"/{keys[first]}", f"{n} points given, the limit is {MAX_QUERY_POINTS} per query")
    for name in ("hs", "speed", "speed_kn", "tp", "power"):
        if name in arrays and (arrays[name] < 0).any():
            bad = int(np.argmax(arrays[name] < 0))
            raise _invalid(f"/{keys[name]}/{bad}", f"{keys[name]}[{bad}] = {arrays[name][bad]:g} must be >= 0")
    speed = arrays["speed"] if "speed" in arrays else arrays["speed_kn"] * KNOT
    heading = arrays["heading_deg"] if direct else heading_from_course(arrays["course_deg"], arrays["wave_from_deg"])
    return Points(speed, arrays["hs"], arrays["tp"], heading, arrays.get("power"), method,
                  extrapolate == "clamp")


@dataclass
class Decoded:
    """A table as the query needs it: one :class:`solver.lookup.Table` per method (values and
    defined mask), and the calm-water data if any."""

    method: str
    values: dict[str, Table]
    defined: dict[str, Table]
    everywhere: dict[str, bool]  # the method is defined at every node: no mask to interpolate
    calm_water: dict[str, Any] | None
    spread: dict[str, Table] = field(default_factory=dict)  # "min", "max": the methods' spread (issue 15)

    @classmethod
    def from_document(cls, doc: dict[str, Any], method: str) -> "Decoded":
        """The ``lookup_table`` section of a result (arrays decoded) ready for queries by ``method``."""
        grid = [np.asarray(doc[k], dtype=float) for k in ("speed", "heading_deg", "tp")]
        defined = {m: np.asarray(a, dtype=float) for m, a in doc["defined"].items()}
        return cls(method=method,
                   values={m: Table(*grid, np.asarray(a)) for m, a in doc["r_aw_per_hs2"].items()},
                   defined={m: Table(*grid, a, tp_method="linear") for m, a in defined.items()},
                   everywhere={m: bool(a.all()) for m, a in defined.items()},
                   calm_water=doc.get("calm_water"),
                   # tables built before issue 15's spread have none: their answers carry no r_aw_min / r_aw_max
                   spread={b: Table(*grid, np.asarray(a)) for b, a in (doc.get("r_aw_per_hs2_spread") or {}).items()})


def _attainable(table: Table, calm: dict[str, Any], p: Points, power: np.ndarray, eta: float) -> np.ndarray:
    """Speed U1 <= U where (R_calm(U1) + Hs^2 T(U1)) U1 / eta_D = power, by bisection on all points
    at once (solver.speedloss's equation; 40 halvings: 1e-12 of the speed range). The table is
    interpolated in heading and Tp once (:meth:`solver.lookup.Table.at_speeds`); each halving is
    then a linear interpolation in speed and the calm-water PCHIP."""
    from scipy.interpolate import PchipInterpolator

    r_calm = PchipInterpolator(np.asarray(calm["speeds"], float), np.asarray(calm["resistance"], float),
                               extrapolate=True)
    nodes = table.at_speeds(p.heading_deg, p.tp)
    hs2 = p.hs ** 2
    lo = np.full_like(p.speed, max(float(calm["speeds"][0]), float(table.speed[0])))
    hi = np.maximum(p.speed, lo)

    def excess(u: np.ndarray) -> np.ndarray:
        return (r_calm(u) + hs2 * table.along_speed(nodes, u)) * u / eta - power

    ok = excess(hi) > 0  # at U itself the power is short: the ship slows down
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        high = excess(mid) > 0
        hi = np.where(ok & high, mid, hi)
        lo = np.where(ok & ~high, mid, lo)
    return np.where(ok, 0.5 * (lo + hi), p.speed)


def answer(table_id: str, decoded: Decoded, p: Points) -> dict[str, Any]:
    """The query's answer: ``r_aw`` (N), ``r_aw_min`` / ``r_aw_max`` (N, the methods' spread,
    interpolated as ``r_aw``), and ``delta_power`` (W), ``attainable_speed`` (m/s) with calm-water
    data, as numpy arrays (NaN where the method is not defined; :func:`encode`)."""
    method = p.method or decoded.method
    if method not in decoded.values:
        raise _invalid("/method", f"the table holds no method {method!r}; it holds {', '.join(decoded.values)}")
    table = decoded.values[method]
    try:
        per_hs2 = table(p.speed, p.heading_deg, p.tp, clamp=p.clamp)
    except OutsideGrid as exc:
        field = {"speed": "speed", "heading_deg": "heading_deg", "tp": "tp"}[exc.field]
        raise _invalid(f"/{field}/{exc.index}", f"{exc}; send \"extrapolate\": \"clamp\" for the nearest grid "
                       "value") from None
    r_aw = p.hs ** 2 * per_hs2
    defined = (None if decoded.everywhere[method]  # the usual case: no mask to interpolate
               else decoded.defined[method](p.speed, p.heading_deg, p.tp, clamp=True) >= 1.0 - 1e-9)
    out: dict[str, Any] = {"table_id": table_id, "method": method, "n": int(r_aw.size),
                           "r_aw": _json(r_aw, defined)}
    for bound, spread in decoded.spread.items():  # within the grid: checked by the table's own call above
        out[f"r_aw_{bound}"] = _json(p.hs ** 2 * spread(p.speed, p.heading_deg, p.tp, clamp=True), defined)
    calm = decoded.calm_water
    if calm is not None:
        eta = float(calm["eta_d"])
        out["delta_power"] = _json(r_aw * p.speed / eta, defined)
        from scipy.interpolate import PchipInterpolator

        power = p.power if p.power is not None else PchipInterpolator(
            np.asarray(calm["speeds"], float), np.asarray(calm["resistance"], float), extrapolate=True)(p.speed) \
            * p.speed / eta
        out["attainable_speed"] = _json(_attainable(table, calm, p, power, eta), defined)
    return out


def _json(values: np.ndarray, defined: np.ndarray | None) -> np.ndarray:
    """An answer array for :func:`encode`: NaN (written as null) where the method is not defined."""
    return values if defined is None else np.where(defined, values, np.nan)


def decode(body: bytes) -> Any:
    """The JSON body: orjson (~10x the stdlib on 100 000-point arrays), the stdlib for what orjson
    refuses but the stdlib reads (NaN, Infinity, integers beyond 64 bits), so that such a point is
    still a 422 naming its index rather than a 400 for the whole body."""
    try:
        return orjson.loads(body)
    except orjson.JSONDecodeError:
        try:
            return json.loads(body)
        except ValueError as exc:
            raise Problem(400, f"the body is not valid JSON: {exc}", slug="malformed-json") from None


def encode(answer: dict[str, Any]) -> bytes:
    """The answer as JSON bytes; numpy arrays written by orjson directly (NaN as null)."""
    return orjson.dumps(answer, option=orjson.OPT_SERIALIZE_NUMPY)
