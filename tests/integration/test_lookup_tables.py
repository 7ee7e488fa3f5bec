"""Lookup tables (issue 11) built by two real worker processes on PostgreSQL + Redis, queried,
downloaded and checked against direct solver runs, on the parametric container ship of examples/.

The table of ``examples/routing/lookup-case.json`` (4 speeds x 13 headings x 7 Tp) is built once
for the module: each speed is a chunk (a Celery task), so two solo workers share it.
"""
from __future__ import annotations

import csv
import io
import json
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from sqlalchemy import func, select

from api.db.models import LookupChunk, LookupTable
from api.db.session import session_scope
from solver.resistance import RECOMMENDED
from worker_support import Workers, service_env, wait_until
from worker.pipeline import run_case_arrays

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parents[2]
CASE = json.loads((ROOT / "examples/routing/lookup-case.json").read_text())
KNOT = 1852.0 / 3600.0
FAST_HEARTBEATS = {"SEAKEEP_HEARTBEAT_INTERVAL_S": "0.5", "SEAKEEP_HEARTBEAT_STALE_S": "3",
                   "SEAKEEP_SWEEP_INTERVAL_S": "1"}


@pytest.fixture(scope="module")
def built(settings_pg, tmp_path_factory, redis_url):
    """(job id, table id, owner's keys) of the table, built by two workers."""
    from fastapi.testclient import TestClient

    from api.app import create_app
    from api.auth.keys import create_key

    tmp = tmp_path_factory.mktemp("lookup-workers")
    pool = Workers(service_env(settings_pg, tmp, **FAST_HEARTBEATS), tmp)
    owner = "routing-owner"
    with session_scope(settings_pg) as session:
        writer = create_key(session, owner, ["jobs:read", "jobs:write"], "writer")
        reader = create_key(session, owner, ["lookups:read"], "router")
        stranger = create_key(session, "someone-else", ["lookups:read"], "stranger")
    try:
        pool.start(wait=False), pool.start(wait=False)
        for w in pool.started:
            w.wait_ready(timeout=60)
        with TestClient(create_app(settings_pg), raise_server_exceptions=False) as client:
            started = time.monotonic()
            answer = client.post("/v1/jobs", json={**CASE, "force": True}, headers={"Authorization": f"Bearer {writer}"})
            assert answer.status_code == 202, answer.text
            job_id = answer.json()["id"]

            def finished():
                job = client.get(f"/v1/jobs/{job_id}", headers={"Authorization": f"Bearer {writer}"}).json()
                return job if job["status"] in ("succeeded", "failed", "cancelled") else None

            job = wait_until(finished, 240, "the lookup table job", interval=0.3)
            build_s = time.monotonic() - started
            assert job["status"] == "succeeded", (job, pool.logs())
            result = client.get(f"/v1/jobs/{job_id}/result", headers={"Authorization": f"Bearer {writer}"}).json()
        print(f"\nlookup table 4 x 13 x 7 built by 2 workers in {build_s:.1f} s")
        yield {"job_id": job_id, "table_id": result["lookup_table"]["id"], "result": result,
               "writer": writer, "reader": reader, "stranger": stranger}
    finally:
        pool.close()


@pytest.fixture
def client(api_client, built):
    api_client.headers.update({"Authorization": f"Bearer {built['reader']}"})
    return api_client


def _query(client, table_id, **body):
    return client.post(f"/v1/lookup-tables/{table_id}/query", json=body)


def test_both_workers_took_part_and_the_table_equals_a_one_process_build(settings_pg, built, client):
    with session_scope(settings_pg) as session:
        chunks = session.scalars(select(LookupChunk).where(LookupChunk.job_id == built["job_id"])).all()
    assert len(chunks) == 4 and all(c.status == "done" for c in chunks)
    assert len({c.worker for c in chunks}) == 2, [c.worker for c in chunks]  # each chunk records its worker

    from worker.pipeline import run_case

    # the one-process build is what `seakeep solve` runs (worker.lookup_chunks.build_local)
    local = run_case(CASE)["lookup_table"]
    one = np.asarray(local["r_aw_per_hs2"]["combined"])
    assert local["id"] is None and np.asarray(local["defined"]["combined"]).all()
    table = np.asarray(built["result"]["lookup_table"]["r_aw_per_hs2"]["combined"])
    assert table.shape == (4, 13, 7)
    np.testing.assert_allclose(table, one, rtol=1e-12, atol=0.0)


def _direct(speed: float, heading: float, hs: float, tp: float) -> float:
    """Mean added resistance (N) of a direct frequency-domain run with one sea state."""
    from worker.lookup_chunks import plan

    p = plan(CASE)
    case = {"hull": CASE["hull"], "mass": CASE["mass"],
            "conditions": {"speeds": [speed], "headings_deg": [heading], "omegas": p.omegas},
            "analysis": {"kind": "frequency_domain", "options": {"added_resistance_methods": ["combined"]}},
            "sea_states": [{"name": "s", "spectrum": "jonswap", "hs": hs, "tp": tp, "gamma": 3.3,
                            "heading_deg": heading}]}
    return float(run_case_arrays(case)["sea_states"][0]["mean_added_resistance"]["combined"][0])


def _direct_spread(speed: float, heading: float, hs: float, tp: float) -> tuple[float, float]:
    """(min, max) of the mean added resistance (N) over the methods of a direct run with every
    method and one sea state (its ``mean_added_resistance_spread``)."""
    from worker.lookup_chunks import plan

    case = {"hull": CASE["hull"], "mass": CASE["mass"],
            "conditions": {"speeds": [speed], "headings_deg": [heading], "omegas": plan(CASE).omegas},
            "analysis": {"kind": "frequency_domain", "options": {}},
            "sea_states": [{"name": "s", "spectrum": "jonswap", "hs": hs, "tp": tp, "gamma": 3.3,
                            "heading_deg": heading}]}
    spread = run_case_arrays(case)["sea_states"][0]["mean_added_resistance_spread"]
    return float(spread["min"][0]), float(spread["max"][0])


def test_the_query_answers_the_methods_spread_equal_to_a_direct_run_at_nodes(built, client):
    body = _query(client, built["table_id"], speed_kn=[12.0, 16.0], heading_deg=[150.0, 30.0], hs=[2.5, 3.0],
                  tp=[9.0, 7.0]).json()
    for i, point in enumerate(((12 * KNOT, 150.0, 2.5, 9.0), (16 * KNOT, 30.0, 3.0, 7.0))):
        low, high = _direct_spread(*point)  # the same per-method integrals: round-off only
        assert body["r_aw_min"][i] == pytest.approx(low, rel=1e-9) and body["r_aw_max"][i] == pytest.approx(high, rel=1e-9)
        assert body["r_aw_min"][i] <= body["r_aw"][i] <= body["r_aw_max"][i]
    assert body["r_aw_max"][0] - body["r_aw_min"][0] > 0.1 * body["r_aw"][0]  # the methods disagree in bow seas


def test_interpolated_values_equal_a_direct_run_at_nodes_and_stay_within_2_percent_mid_cell(built, client):
    # at a node: the same integral of the same regular-wave values (round-off only)
    node = _query(client, built["table_id"], speed_kn=[12.0], heading_deg=[150.0], hs=[2.5], tp=[9.0]).json()
    assert node["r_aw"][0] == pytest.approx(_direct(12 * KNOT, 150.0, 2.5, 9.0), rel=1e-9)
    # mid-cell in all three: 1 kn, 7.5 deg and 0.5 s from the nodes; a direct run at that very point
    mid = _query(client, built["table_id"], speed_kn=[13.0], heading_deg=[157.5], hs=[2.5], tp=[9.5]).json()
    direct = _direct(13 * KNOT, 157.5, 2.5, 9.5)
    assert abs(mid["r_aw"][0] / direct - 1.0) < 0.02, (mid["r_aw"][0], direct)


def test_metocean_conventions(built, client):
    tid = built["table_id"]
    head = _query(client, tid, speed_kn=[12.0], heading_deg=[180.0], hs=[3.0], tp=[9.0]).json()["r_aw"][0]
    # course 90 (East) with waves from 90: waves meet the bow; Copernicus names as aliases
    east = _query(client, tid, speed_kn=[12.0], course_deg=[90.0], VMDR=[90.0], VHM0=[3.0], VTPK=[9.0]).json()
    assert east["r_aw"][0] == pytest.approx(head, rel=1e-12)
    # starboard bow (waves from 30 on a northbound course) and port bow (from 330): same for a symmetric hull
    bows = _query(client, tid, speed_kn=[12.0, 12.0], course_deg=[0.0, 0.0], mwd=[30.0, 330.0], swh=[3.0, 3.0],
                  pp1d=[9.0, 9.0]).json()["r_aw"]
    assert bows[0] == pytest.approx(bows[1], rel=1e-12)
    assert bows[0] == pytest.approx(_query(client, tid, speed_kn=[12.0], heading_deg=[150.0], hs=[3.0],
                                           tp=[9.0]).json()["r_aw"][0], rel=1e-12)
    # following seas (waves from astern, 180 on a northbound course): the small following-sea value
    following = _query(client, tid, speed_kn=[12.0], course_deg=[0.0], wave_from_deg=[180.0], hs=[3.0],
                       tp=[9.0]).json()["r_aw"][0]
    assert following == pytest.approx(_query(client, tid, speed_kn=[12.0], heading_deg=[0.0], hs=[3.0],
                                             tp=[9.0]).json()["r_aw"][0], rel=1e-12)
    assert abs(following) < 0.4 * head, (following, head)  # 21 kN against 82 kN in head seas (Tp 9 s, 12 kn)


def test_calm_water_gives_added_power_and_attainable_speed(built, client):
    body = _query(client, built["table_id"], speed_kn=[14.0, 14.0], heading_deg=[180.0, 180.0], hs=[0.0, 4.0],
                  tp=[9.0, 9.0]).json()
    u = 14.0 * KNOT
    assert body["delta_power"][1] == pytest.approx(body["r_aw"][1] * u / 0.7, rel=1e-12)
    assert body["attainable_speed"][0] == pytest.approx(u, rel=1e-12)  # calm: no loss
    assert body["attainable_speed"][1] < u


@pytest.mark.parametrize(("body", "status", "pointer"), [
    ({"speed": [5.0, 5.0], "hs": [1.0, float("nan")], "tp": [8.0, 8.0], "heading_deg": [180.0, 180.0]}, 422, "/hs/1"),
    ({"speed": [5.0], "hs": [-1.0], "tp": [8.0], "heading_deg": [180.0]}, 422, "/hs/0"),
    ({"speed": [5.0, 6.0], "hs": [1.0], "tp": [8.0, 8.0], "heading_deg": [180.0, 180.0]}, 422, "/hs"),
    ({"speed": [6.0, 60.0], "hs": [1.0, 1.0], "tp": [8.0, 8.0], "heading_deg": [180.0, 180.0]}, 422, "/speed/1"),
    ({"speed": [5.0], "hs": [1.0], "tp": [8.0]}, 422, "/heading_deg"),
    ({"speed": [0.0] * 100_001, "hs": [0.0] * 100_001, "tp": [8.0] * 100_001, "heading_deg": [0.0] * 100_001},
     422, "/speed"),
])
def test_a_bad_query_names_the_field_and_index_and_changes_nothing(settings_pg, built, client, body, status, pointer):
    with session_scope(settings_pg) as session:
        before = session.scalar(select(func.count()).select_from(LookupTable))
    answer = client.post(f"/v1/lookup-tables/{built['table_id']}/query", content=json.dumps(body),
                         headers={"Content-Type": "application/json"})
    assert answer.status_code == status, answer.text
    assert answer.headers["content-type"].startswith("application/problem+json")
    assert answer.json()["errors"][0]["pointer"] == pointer
    with session_scope(settings_pg) as session:
        assert session.scalar(select(func.count()).select_from(LookupTable)) == before


def test_unknown_or_another_owners_table_is_404_and_a_key_without_the_scope_403(api_client, built):
    body = {"speed": [5.0], "hs": [1.0], "tp": [8.0], "heading_deg": [180.0]}
    # the owner's query puts the table in this process's cache: the stranger must still get a 404
    assert api_client.post(f"/v1/lookup-tables/{built['table_id']}/query", json={**body, "extrapolate": "clamp"},
                           headers={"Authorization": f"Bearer {built['reader']}"}).status_code == 200
    for key, table_id, status in ((built["reader"], "no-such-table", 404), (built["stranger"], built["table_id"], 404),
                                  (built["writer"], built["table_id"], 403)):
        answer = api_client.post(f"/v1/lookup-tables/{table_id}/query", json=body,
                                 headers={"Authorization": f"Bearer {key}"})
        assert answer.status_code == status, answer.text
        assert answer.headers["content-type"].startswith("application/problem+json")


def test_the_job_result_names_the_table_and_the_list_and_get_describe_it(built, client):
    assert built["result"]["lookup_table"]["id"] == built["table_id"]
    listed = client.get("/v1/lookup-tables").json()["items"]
    assert built["table_id"] in [t["id"] for t in listed]
    one = client.get(f"/v1/lookup-tables/{built['table_id']}").json()
    assert one["method"] == "combined" and one["version"] >= 1 and one["job_id"] == built["job_id"]  # the case's
    assert one["table"]["recommended"] == RECOMMENDED and "combined" in one["table"]["spread"]["methods"]
    assert "faltinsen_short_wave" not in one["table"]["spread"]["methods"] and "r_aw_per_hs2_spread" not in one["table"]
    assert one["table"]["speed"] == pytest.approx([v * KNOT for v in (10, 12, 14, 16)])
    assert one["table"]["units"]["r_aw_per_hs2"] == "N m-2" and "head seas" in one["table"]["conventions"]["heading_deg"]


def test_netcdf_and_csv_downloads_and_the_offline_adapter_agree_with_the_batch_endpoint(built, client, tmp_path):
    nc = client.get(f"/v1/lookup-tables/{built['table_id']}/table.nc")
    assert nc.status_code == 200
    path = tmp_path / "table.nc"
    path.write_bytes(nc.content)
    with xr.open_dataset(path) as ds:
        var = ds["r_aw_per_hs2_combined"]
        assert var.dims == ("speed", "heading_deg", "tp") and var.attrs["units"] == "N m-2"
        assert ds["tp"].attrs["standard_name"] == "sea_surface_wave_period_at_variance_spectral_density_maximum"
        assert ds.attrs["Conventions"] == "CF-1.8"
        np.testing.assert_array_equal(var.values, built["result"]["lookup_table"]["r_aw_per_hs2"]["combined"])
        for bound in ("min", "max"):
            spread = ds[f"r_aw_per_hs2_spread_{bound}"]
            assert spread.dims == ("speed", "heading_deg", "tp") and spread.attrs["units"] == "N m-2"
            np.testing.assert_array_equal(spread.values,
                                          built["result"]["lookup_table"]["r_aw_per_hs2_spread"][bound])
    rows = list(csv.DictReader(io.StringIO(client.get(f"/v1/lookup-tables/{built['table_id']}/table.csv").text)))
    assert len(rows) == 4 * 13 * 7 and rows[0]["method"] == "combined"
    assert float(rows[0]["r_aw_per_hs2_min"]) == built["result"]["lookup_table"]["r_aw_per_hs2_spread"]["min"][0][0][0]
    assert all(float(r["r_aw_per_hs2_min"]) <= float(r["r_aw_per_hs2"]) <= float(r["r_aw_per_hs2_max"]) for r in rows)

    sys.path.insert(0, str(ROOT / "examples/routing"))
    try:
        from routing_adapter import OfflineTable
    finally:
        sys.path.pop(0)
    rng = np.random.default_rng(11)
    n = 500
    speed, course = rng.uniform(10 * KNOT, 16 * KNOT, n), rng.uniform(0, 360, n)
    hs, tp, wave_from = rng.uniform(0, 6, n), rng.uniform(6, 12, n), rng.uniform(0, 360, n)
    offline = OfflineTable(str(path)).added_resistance(speed, course, hs, tp, wave_from)
    online = _query(client, built["table_id"], speed=speed.tolist(), course_deg=course.tolist(), hs=hs.tolist(),
                    tp=tp.tolist(), wave_from_deg=wave_from.tolist()).json()["r_aw"]
    np.testing.assert_allclose(offline, online, rtol=1e-12, atol=1e-9)


def test_a_frequency_domain_result_as_netcdf(api_client, make_key, built):
    """GET /v1/jobs/{id}/result.nc of any job (here the lookup job: its table on speed, heading_deg, tp)."""
    answer = api_client.get(f"/v1/jobs/{built['job_id']}/result.nc", headers={"Authorization": f"Bearer {built['writer']}"})
    assert answer.status_code == 200
    ds = xr.open_dataset(io.BytesIO(answer.content), engine="h5netcdf")
    assert ds["lookup_table_r_aw_per_hs2_combined"].dims == ("speed", "heading_deg", "tp")
