#!/usr/bin/env python
"""The seed paper's container ship as case documents: ``examples/fang2013-*.json``.

Fang, Lee & Huang (2013, Ocean Eng. 57:34-48) publish the particulars of their ship (Table 1)
but no offsets. This script reads them from ``fang2013/case.csv`` of the validation folder
(``SEAKEEP_VALIDATION_DIR`` or ``../shared/validation``) and generates a likeness with
:func:`solver.generators.parametric_hull` (sectional-area curve + Lewis sections,
wall-sided above the waterline to the deck):

- L 185.5 m, B 30.5 m, D 16.6 m, T 5.9 m, C_B 0.58, C_P 0.60 (so C_M = C_B / C_P = 0.967),
  LCB at the paper's LCG, 0.33 m forward of midship (level trim);
- loading (the paper gives only the LCG): mass = rho x the generated volume, LCG over the
  generated LCB, kyy = kzz = 0.25 L (the usual value for a container ship, and the issue's
  first look), kxx = 0.328 B and KG for GM_T = 1.0 m (as examples/container-case.json; roll
  plays no part in head seas).

Documents (the committed JSON needs no outside data; ``--check`` compares them with a fresh
build, tests/validation/test_fang2013.py runs it):

- ``fang2013-hull.json``: body for ``POST /v1/hulls``;
- ``fang2013-frequency-domain-case.json``: the paper's speed (22.22 kn) and its three frequencies
  (0.384, 0.478, 0.638 rad/s), head seas;
- ``fang2013-time-domain-case.json``: the time domain at the heave-pitch resonance, 0.478 rad/s,
  a = 1.4 m, F_A(t) by the paper's eq. 15 (``added_resistance: "salvesen"``);
- ``fang2013-flare-study-case.json``: the paper's flare study at 0.478 rad/s, a = 0.6, 1.0, 1.4 m,
  flare changes -5 ... 15 deg (its Table 5), F_A by eq. 15.

Usage: ``.venv/bin/python examples/fang2013.py [--check]``.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from solver.generators import parametric_hull  # noqa: E402
from solver.hull import Hull, hull_to_dict  # noqa: E402
from solver.hydrostatics import hydrostatics  # noqa: E402

KNOT = 1852.0 / 3600.0  # m/s
RHO, G = 1025.0, 9.80665
#: pitch radius of gyration chosen for the paper's ship, as a fraction of L (module docstring)
KYY_OVER_L = 0.25
NAMES = ("fang2013-hull.json", "fang2013-frequency-domain-case.json", "fang2013-time-domain-case.json",
         "fang2013-flare-study-case.json")


def validation_dir() -> Path:
    env = os.environ.get("SEAKEEP_VALIDATION_DIR")
    return Path(env) if env else ROOT.parent / "shared" / "validation"


def particulars(folder: Path | None = None) -> dict[str, str]:
    """``case.csv`` of the paper as {quantity: value text} (comment lines skipped)."""
    path = (folder or validation_dir()) / "fang2013" / "case.csv"
    rows = csv.DictReader(line for line in path.read_text().splitlines() if not line.startswith("#"))
    return {row["quantity"]: row["value"] for row in rows}


def ship(p: dict[str, str]) -> tuple[Hull, dict]:
    """The generated hull and its mass block (module docstring) from the paper's particulars."""
    lpp, beam, depth, draft = (float(p[k]) for k in ("lpp", "beam", "depth", "draft"))
    cb, cp = float(p["cb"]), float(p["cp"])
    hull = parametric_hull(lpp, beam, draft, cb=cb, cm=cb / cp, lcb=0.5 * lpp + float(p["lcg_fwd_of_midship"]),
                           depth=depth, n_stations=25, n_points=25, name="fang2013-container")
    hs = hydrostatics(hull, vcg=0.0, rho=RHO, g=G)
    mass = {"lcg": round(hs.lcb, 4), "vcg": round(hs.kb + hs.bm_t - 1.0, 4), "kxx": round(0.328 * beam, 3),
            "kyy": round(KYY_OVER_L * lpp, 3), "kzz": round(KYY_OVER_L * lpp, 3)}
    return hull, mass


def grid(folder: Path | None = None) -> dict:
    """The paper's ship and case grid for scripts and tests: ``particulars``, ``hull``, ``mass``
    (:class:`solver.mass.MassProperties`, mass = rho x volume), ``hydrostatics``, ``speed``
    (m/s), ``omegas`` (rad/s), ``amplitudes`` (m), ``flares`` (deg)."""
    from solver.mass import MassProperties

    p = particulars(folder)
    hull, m = ship(p)
    hs = hydrostatics(hull, vcg=m["vcg"], rho=RHO, g=G)
    return {
        "particulars": p, "hull": hull, "hydrostatics": hs,
        "mass": MassProperties(RHO * hs.volume, m["lcg"], m["vcg"], m["kxx"], m["kyy"], m["kzz"]),
        "speed": float(p["speed"]) * KNOT,
        "omegas": [float(w) for w in p["wave_frequencies"].split()],
        "amplitudes": [float(a) for a in p["wave_amplitudes"].split()],
        "flares": [float(f) for f in p["flare_angles"].split()],
    }


def _rounded(hull: Hull, decimals: int = 6) -> dict:
    doc = hull_to_dict(hull)
    for st in doc["stations"]:
        st["x"] = round(st["x"], decimals)
        st["offsets"] = [[round(y, decimals) + 0.0, round(z, decimals) + 0.0] for y, z in st["offsets"]]
    return doc


def documents(folder: Path | None = None) -> dict[str, dict]:
    p = particulars(folder)
    hull, mass = ship(p)
    body = {"hull": _rounded(hull), "mass": mass, "environment": {"rho": RHO, "g": G}}
    speed = round(float(p["speed"]) * KNOT, 4)
    omegas = [float(w) for w in p["wave_frequencies"].split()]
    amplitudes = [float(a) for a in p["wave_amplitudes"].split()]
    flares = [float(f) for f in p["flare_angles"].split()]
    resonance = omegas[1]  # 0.478 rad/s, near the heave-pitch resonance (case.csv)
    return {
        NAMES[0]: body,
        NAMES[1]: body | {"conditions": {"speeds": [speed], "headings_deg": [180], "omegas": omegas},
                          "analysis": {"kind": "frequency_domain", "options": {}}},
        NAMES[2]: body | {"analysis": {"kind": "time_domain", "options": {
            "amplitude": amplitudes[-1], "omega": resonance, "heading_deg": 180, "speed": speed,
            "added_resistance": "salvesen", "max_points": 1000}}},
        NAMES[3]: body | {"analysis": {"kind": "flare_study", "options": {
            "amplitudes": amplitudes, "omegas": [resonance], "flare_deg": flares, "heading_deg": 180,
            "speed": speed, "added_resistance": "salvesen"}}},
    }


def _dump(doc: dict) -> str:
    """Indented JSON with each station's offsets on one line."""
    text = json.dumps(doc, indent=1, allow_nan=False)
    import re

    return re.sub(r"\[\s*\[[^\]]*\](?:,\s*\[[^\]]*\])*\s*\]",
                  lambda m: re.sub(r"\s+", "", m.group(0)).replace(",[", ", ["), text) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the committed files instead of writing")
    args = ap.parse_args(argv)
    stale = []
    for name, doc in documents().items():
        path = ROOT / "examples" / name
        text = _dump(doc)
        if args.check:
            if not path.is_file() or path.read_text() != text:
                stale.append(name)
        else:
            path.write_text(text)
            print(f"wrote examples/{name}")
    if stale:
        print("out of date (run examples/fang2013.py): " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
