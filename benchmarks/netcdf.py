"""CPU time of the netCDF writer (api.results.netcdf.write_netcdf) on the container example's
result (``GET /v1/jobs/{id}/result.nc``, ~980 variables) and on a default lookup table
(``GET /v1/lookup-tables/{id}/table.nc``), beside xarray's h5netcdf engine on the same Dataset.

The result: examples/container-case.json through ``worker.pipeline.run_case_arrays``. The table:
the default grid's layout (26 speeds x 13 headings x 18 Tp, every method, ``worker.lookup_chunks``)
filled with random numbers (the write time depends on the shapes, not the values). Each file is
read back by xarray (h5netcdf engine) and compared with ``dataset()``.

    .venv/bin/python benchmarks/netcdf.py
"""
from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _documents() -> dict[str, tuple[dict, dict]]:
    from api.jobs.service import inline_spec
    from api.schemas.case import CaseIn
    from worker import lookup_chunks
    from worker.pipeline import run_case_arrays

    case = json.loads((ROOT / "examples" / "container-case.json").read_text())
    result = run_case_arrays(inline_spec(CaseIn.model_validate(case)))
    spec = {"hull": case["hull"], "mass": case["mass"], "analysis": {"kind": "lookup_table", "options": {}}}
    p = lookup_chunks.plan(spec)
    table = lookup_chunks.table_document(p, "bench", 1, spec)
    rng = np.random.default_rng(1)
    shape = (len(p.speeds), len(p.headings_deg), len(p.tp))
    for method in p.methods:
        table["r_aw_per_hs2"][method] = rng.uniform(0.0, 1e4, shape)
        table["defined"][method] = rng.uniform(size=shape) > 0.1
    for bound in lookup_chunks.SPREAD_BOUNDS:
        table["r_aw_per_hs2_spread"][bound] = rng.uniform(0.0, 1e4, shape)
    return {"container result.nc": (result, {}),
            "default table.nc": ({"lookup_table": table, "provenance": {}}, {"strip_section": True})}


def _h5netcdf(document: dict, path: str, **kw) -> None:
    """The same Dataset and encoding through xarray's h5netcdf engine (the alternative measured)."""
    from api.results import netcdf

    ds = netcdf.dataset(document, **kw)
    encoding = {n: dict(netcdf.ENCODING) if ds[n].nbytes > netcdf.COMPRESS_ABOVE_BYTES else {} for n in ds.data_vars}
    ds.to_netcdf(path, engine="h5netcdf", encoding=encoding)


def main() -> int:
    import xarray as xr

    from api.results.netcdf import ENGINE, dataset, write_netcdf

    print(f"load average {os.getloadavg()[0]:.2f}")
    for label, (document, kw) in _documents().items():
        for writer, name in ((write_netcdf, f"write_netcdf ({ENGINE})"), (_h5netcdf, "xarray h5netcdf")):
            fd, path = tempfile.mkstemp(suffix=".nc")
            os.close(fd)
            try:
                cpu, wall = time.process_time(), time.perf_counter()
                writer(document, path, **kw)
                cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
                with xr.open_dataset(path, engine="h5netcdf") as got:
                    same, n = got.identical(dataset(document, **kw)), len(got.variables)
                print(f"{label:20s} {name:24s} {cpu:6.2f} s cpu {wall:6.2f} s wall {os.path.getsize(path) / 1e6:6.2f} MB"
                      f"  {n} variables, read back identical: {same}")
            finally:
                os.unlink(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
