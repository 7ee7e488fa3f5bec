"""The 12 speeds x 73 headings x 140 frequencies grid of issue 13 (122 640 wave cases) succeeds
through a real ``seakeep worker`` (Redis db 15 + PostgreSQL), and its JSON, CSV, netCDF and
``?include=`` views agree. Before the arrays storage it ran 12.7 s, peaked at 3.1 GiB and failed
``internal-error`` (the 70 MiB JSON document was over the 64 MiB cap). Prints the worker's peak
memory (VmHWM of the solo worker process, where the task runs) and the elapsed times.
"""
from __future__ import annotations

import csv
import io
import json
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from worker_support import Workers, service_env, wait_until

pytestmark = [pytest.mark.integration, pytest.mark.slow]

CASE = Path(__file__).resolve().parents[2] / "examples" / "container-case.json"
GRID = (12, 73, 140)


def large_case() -> dict:
    case = json.loads(CASE.read_text())
    case["conditions"] = {"speeds": [float(v) for v in np.linspace(0.0, 11.0, GRID[0])],
                          "headings_deg": [float(v) for v in np.linspace(0.0, 180.0, GRID[1])],
                          "omegas": [float(v) for v in np.linspace(0.2, 2.0, GRID[2])]}
    return {**case, "force": True}


def vm_hwm_mib(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return float("nan")


@pytest.fixture
def workers(settings_pg, tmp_path):
    pool = Workers(service_env(settings_pg, tmp_path), tmp_path)
    yield pool
    pool.close()


def test_the_122640_case_grid_succeeds_and_its_views_agree(api_client, auth, workers):
    api_client.headers.update(auth)
    worker = workers.start()
    baseline = vm_hwm_mib(worker.proc.pid)
    started = time.monotonic()
    response = api_client.post("/v1/jobs", json=large_case())
    assert response.status_code == 202, response.text
    job_id = response.json()["id"]

    def finished():
        body = api_client.get(f"/v1/jobs/{job_id}").json()
        return body if body["status"] in ("succeeded", "failed", "cancelled") else None

    job = wait_until(finished, 600, "the large job to finish")
    run_s = time.monotonic() - started
    peak = vm_hwm_mib(worker.proc.pid)
    assert job["status"] == "succeeded", (job, workers.logs())

    t0 = time.monotonic()
    whole = api_client.get(f"/v1/jobs/{job_id}/result")
    json_s = time.monotonic() - t0
    assert whole.status_code == 200
    document = whole.json()
    heave = np.asarray(document["raos"]["heave"]["amplitude"])
    assert heave.shape == GRID and np.isfinite(heave).all()

    t0 = time.monotonic()
    part = api_client.get(f"/v1/jobs/{job_id}/result", params={"include": "raos.heave,added_resistance"})
    include_s = time.monotonic() - t0
    assert part.status_code == 200
    part_doc = part.json()
    assert set(part_doc) == {"raos", "added_resistance"}
    assert part_doc["raos"]["heave"] == document["raos"]["heave"]  # exactly the same numbers
    assert part_doc["added_resistance"] == document["added_resistance"]

    t0 = time.monotonic()
    nc_response = api_client.get(f"/v1/jobs/{job_id}/result", params={"format": "netcdf"})
    netcdf_s = time.monotonic() - t0
    assert nc_response.status_code == 200
    nc = xr.open_dataset(io.BytesIO(nc_response.content), engine="h5netcdf")
    np.testing.assert_array_equal(nc["raos_heave_amplitude"].values, heave)  # binary: exact
    combined = np.asarray(document["added_resistance"]["methods"]["combined"]["raw_per_zeta2"])
    np.testing.assert_array_equal(nc["added_resistance_methods_combined_raw_per_zeta2"].values, combined)
    nc.close()

    t0 = time.monotonic()
    csv_response = api_client.get(f"/v1/jobs/{job_id}/result",
                                  params={"format": "csv", "include": "raos.heave.amplitude"})
    csv_s = time.monotonic() - t0
    assert csv_response.status_code == 200
    rows = list(csv.DictReader(io.StringIO(csv_response.text)))
    assert len(rows) == heave.size
    speeds, headings, omegas = (np.asarray(document["raos"][k]) for k in ("speed", "heading_deg", "omega"))
    for r in rows[:: 997]:  # every 997th row: its coordinates index the same value (repr round-trips)
        s, h, w = (int(np.flatnonzero(a == float(r[k]))[0]) for a, k in
                   ((speeds, "speed"), (headings, "heading_deg"), (omegas, "omega")))
        assert float(r["value"]) == heave[s, h, w]

    bad = api_client.get(f"/v1/jobs/{job_id}/result", params={"include": "raos.heaving"})
    assert bad.status_code == 422 and bad.json()["errors"][0]["parameter"] == "include"
    print(f"\n122 640 cases: job {run_s:.1f} s; worker VmHWM {peak:.0f} MiB (idle {baseline:.0f} MiB); "
          f"GET json {json_s:.2f} s ({len(whole.content) / 2**20:.1f} MiB), include {include_s:.2f} s, "
          f"netcdf {netcdf_s:.2f} s ({len(nc_response.content) / 2**20:.1f} MiB), csv heave {csv_s:.2f} s")
    assert peak < 2048, "worker memory should stay well under the 3.1 GiB the one-call solve took"
