"""Answer a weather-routing tool's question from a seakeep lookup table, offline or through the API.

    added_resistance(speed, course, hs, tp, wave_from) -> R_aw (N)

speed in m/s, course and wave_from in degrees clockwise from North (wave_from: the direction the
waves come FROM, as Copernicus Marine ``VMDR`` and ERA5 ``mwd``), hs the significant wave height
(m, ``VHM0`` / ``swh``), tp the peak period (s, ``VTPK`` / ``pp1d``); arrays of equal length.

Offline (:class:`OfflineTable`): needs only xarray and scipy and the ``table.nc`` downloaded from
``GET /v1/lookup-tables/{id}/table.nc``; interpolates as the service does (linear in speed and in
the relative heading, PCHIP in Tp). Online (:func:`added_resistance_online`): the same question
to ``POST /v1/lookup-tables/{id}/query`` (any HTTP client; here the standard library).

    python routing_adapter.py table.nc 7.5 90 3.0 9.0 90      # offline: one point
    python routing_adapter.py --url https://host --key sk_... --table ID 7.5 90 3.0 9.0 90

Conventions (docs/ROUTING.md): the relative heading beta = course - wave_from - 180 (mod 360),
180 = head seas, 0 = following seas; the hull is symmetric, so beta and 360 - beta are the same.
"""
from __future__ import annotations

import argparse
import json
import sys
import urllib.request

import numpy as np
import xarray as xr
from scipy.interpolate import PchipInterpolator


def relative_heading(course_deg, wave_from_deg):
    """beta (deg, folded into 0-180) of waves from ``wave_from_deg`` for a ship on ``course_deg``."""
    beta = np.mod(np.asarray(course_deg, float) - np.asarray(wave_from_deg, float) - 180.0, 360.0)
    return np.where(beta > 180.0, 360.0 - beta, beta)


class OfflineTable:
    """A downloaded ``table.nc``: ``r_aw_per_hs2_<method>`` (N/m^2) on (speed, heading_deg, tp)."""

    def __init__(self, path: str, method: str | None = None) -> None:
        with xr.open_dataset(path) as ds:
            meta = json.loads(ds.attrs["seakeep_metadata"])["lookup_table"]
            self.method = method or meta["method"]
            var = ds[f"r_aw_per_hs2_{self.method}"]
            self.speed, self.heading, self.tp = (ds[k].values for k in ("speed", "heading_deg", "tp"))
            values = var.transpose("speed", "heading_deg", "tp").values
        # cubic pieces in Tp at every (speed, heading) node: value = sum_k c[k] (tp - tp_i)^(3 - k)
        self._c = PchipInterpolator(self.tp, values, axis=2).c if self.tp.size > 1 else None
        self._values = values

    @staticmethod
    def _cell(grid, x):
        i = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, max(grid.size - 2, 0))
        f = np.zeros_like(x) if grid.size == 1 else (x - grid[i]) / (grid[i + 1] - grid[i])
        return i, np.minimum(i + 1, grid.size - 1), f

    def per_hs2(self, speed, heading_deg, tp):
        """The table (N/m^2) at the points; values outside the grid are clamped onto it."""
        u = np.clip(np.asarray(speed, float), self.speed[0], self.speed[-1])
        h = np.clip(np.asarray(heading_deg, float), self.heading[0], self.heading[-1])
        t = np.clip(np.asarray(tp, float), self.tp[0], self.tp[-1])
        i_s, j_s, f_s = self._cell(self.speed, u)
        i_h, j_h, f_h = self._cell(self.heading, h)
        i_t, _, _ = self._cell(self.tp, t)
        dt = t - self.tp[i_t]

        def along_tp(s, hh):
            if self._c is None:
                return self._values[s, hh, 0]
            c = self._c[:, i_t, s, hh]
            return ((c[0] * dt + c[1]) * dt + c[2]) * dt + c[3]

        return ((along_tp(i_s, i_h) * (1 - f_h) + along_tp(i_s, j_h) * f_h) * (1 - f_s)
                + (along_tp(j_s, i_h) * (1 - f_h) + along_tp(j_s, j_h) * f_h) * f_s)

    def added_resistance(self, speed, course, hs, tp, wave_from):
        """Mean added resistance R_aw = Hs^2 * table (N) at each point."""
        return np.asarray(hs, float) ** 2 * self.per_hs2(speed, relative_heading(course, wave_from), tp)


def added_resistance_online(base_url: str, key: str, table_id: str, speed, course, hs, tp, wave_from,
                            extrapolate: str = "clamp") -> np.ndarray:
    """The same question to the batch endpoint (up to 100 000 points per call)."""
    body = {"speed": np.asarray(speed, float).tolist(), "course_deg": np.asarray(course, float).tolist(),
            "VHM0": np.asarray(hs, float).tolist(), "VTPK": np.asarray(tp, float).tolist(),
            "VMDR": np.asarray(wave_from, float).tolist(), "extrapolate": extrapolate}
    request = urllib.request.Request(f"{base_url.rstrip('/')}/v1/lookup-tables/{table_id}/query",
                                     data=json.dumps(body).encode(), method="POST",
                                     headers={"Authorization": f"Bearer {key}", "Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=60) as answer:
        return np.asarray(json.load(answer)["r_aw"], dtype=float)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("table", nargs="?", help="table.nc (offline)")
    parser.add_argument("--url"), parser.add_argument("--key"), parser.add_argument("--table-id")
    parser.add_argument("point", nargs=5, type=float, metavar=("SPEED", "COURSE", "HS", "TP", "WAVE_FROM"))
    args = parser.parse_args(argv)
    if args.url:
        r = added_resistance_online(args.url, args.key, args.table_id, *([v] for v in args.point))
    else:
        r = OfflineTable(args.table).added_resistance(*([v] for v in args.point))
    print(f"R_aw = {r[0]:.6g} N")
    return 0


if __name__ == "__main__":
    sys.exit(main())
