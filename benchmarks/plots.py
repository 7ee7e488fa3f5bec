"""Plots of the container example: first render and cached render of each, and the job page.

Solves ``examples/container-case.json`` (5 speeds x 4 headings x 27 wavelengths, 2 sea states,
2 points) with the pipeline, stores it as a succeeded job in a fresh embedded (SQLite) database
and then measures, in this process through the app (``api.app.create_app``, ASGI in process):

- the solve itself (``worker.pipeline.run_case``);
- each plot's first render (matplotlib -> SVG, stored in ``plot_cache``) and cached answer, via
  ``GET /v1/jobs/{id}/plots/<name>.svg`` with an admin key;
- the job page's HTML (``GET /admin/jobs/{id}``) and the page with all its plots, cold and cached.

Wall time and this process's CPU time (the second grows less with other load on the machine).

With ``--serve`` it then measures what a user sees through a real ``seakeep serve`` (embedded
SQLite, its own worker process, a fresh ``SEAKEEP_HOME``, a free port): the container job is
submitted, the time until it succeeded and until the worker has drawn its plots (``GET
.../plots/<name>.svg`` of the last plot answering from the cache), then the job page with
every plot (cold: first visit, but pre-rendered by the worker) and the JSON, CSV and netCDF
downloads (size, wall time).

    .venv/bin/python benchmarks/plots.py [--serve]
"""
from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _timed(call):  # (result, wall s, cpu s)
    wall, cpu = time.perf_counter(), time.process_time()
    out = call()
    return out, time.perf_counter() - wall, time.process_time() - cpu


def main() -> int:
    from fastapi.testclient import TestClient

    from api.app import create_app
    from api.auth.keys import create_key
    from api.db.migrate import upgrade
    from api.db.models import Job, new_id, utcnow
    from api.db.session import session_scope
    from api.jobs.service import inline_spec
    from api.schemas.case import CaseIn
    from api.settings import Settings
    from worker import lifecycle
    from worker.pipeline import run_case

    case = json.loads((ROOT / "examples" / "container-case.json").read_text())
    spec = inline_spec(CaseIn.model_validate(case))
    document, solve_s, solve_cpu = _timed(lambda: run_case(spec))
    print(f"solve (run_case)                   {solve_s:6.2f} s wall  {solve_cpu:6.2f} s cpu")

    settings = Settings(home=Path(tempfile.mkdtemp(prefix="seakeep-bench-plots-")), embedded_worker=False)
    settings.ensure_home()
    upgrade(settings.database_url)
    job_id = new_id()
    with session_scope(settings) as session:
        key = create_key(session, "bench", ["admin"], "benchmarks/plots.py")
        session.add(Job(id=job_id, owner="bench", kind="frequency_domain", status="running", spec=spec,
                        spec_hash="bench", attempts=1, started_at=utcnow(), created_at=utcnow()))
    assert lifecycle.succeed(job_id, document, attempt=1, settings=settings)
    client = TestClient(create_app(settings))
    headers = {"Authorization": f"Bearer {key}"}
    names = client.get(f"/v1/jobs/{job_id}/plots", headers=headers).json()["items"]
    first = cached = first_cpu = cached_cpu = 0.0
    print(f"{'plot':32s} {'first (s)':>10s} {'cpu (s)':>8s} {'cached (s)':>11s} {'cpu (s)':>8s} {'SVG kB':>7s}")
    for item in names:
        url = f"/v1/jobs/{job_id}/plots/{item['name']}.svg"  # the job page's own route would warm them all
        answer, a, a_cpu = _timed(lambda: client.get(url, headers=headers))
        _, b, b_cpu = _timed(lambda: client.get(url, headers=headers))
        assert answer.status_code == 200, answer.text[:300]
        first, cached, first_cpu, cached_cpu = first + a, cached + b, first_cpu + a_cpu, cached_cpu + b_cpu
        print(f"{item['name']:32s} {a:10.3f} {a_cpu:8.3f} {b:11.4f} {b_cpu:8.4f} {len(answer.content) / 1000:7.1f}")
    print(f"all plots: first render {first:.2f} s wall ({first_cpu:.2f} s cpu), "
          f"cached {cached:.3f} s ({cached_cpu:.3f} s cpu)")
    page, html_s, _ = _timed(lambda: client.get(f"/admin/jobs/{job_id}", headers=headers))
    assert page.status_code == 200, page.text[:500]
    print(f"job page HTML                      {html_s:6.3f} s  ({len(names)} plots on it)")
    print(f"job page with every plot: cold {html_s + first:.2f} s, cached {html_s + cached:.3f} s "
          "(one request at a time)")
    if "--serve" in sys.argv:
        _through_serve(case)
    return 0


def _free_port() -> int:
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _through_serve(case: dict) -> None:
    """The container job through a real ``seakeep serve`` with its embedded worker."""
    import os
    import signal
    import subprocess

    import httpx
    from sqlalchemy import create_engine, func, select

    from api.db.models import PlotCache

    home = Path(tempfile.mkdtemp(prefix="seakeep-bench-serve-"))
    port = _free_port()
    env = {**os.environ, "SEAKEEP_HOME": str(home)}
    seakeep = str(Path(sys.executable).with_name("seakeep"))
    server = subprocess.Popen([seakeep, "serve", "--port", str(port)], env=env, cwd=home,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        base = f"http://127.0.0.1:{port}"
        deadline = time.monotonic() + 60
        while not (home / "admin.key").exists() or not _up(httpx, base):
            assert time.monotonic() < deadline and server.poll() is None, "seakeep serve did not start"
            time.sleep(0.2)
        database = create_engine(f"sqlite:///{home / 'seakeep.db'}")
        headers = {"Authorization": f"Bearer {(home / 'admin.key').read_text().strip()}"}
        with httpx.Client(base_url=base, headers=headers, timeout=300) as http:
            start = time.perf_counter()
            job = http.post("/v1/jobs", json=case)
            assert job.status_code in (200, 201, 202), job.text[:300]
            job_id = job.json()["id"]
            while (status := http.get(f"/v1/jobs/{job_id}").json()["status"]) not in ("succeeded", "failed"):
                time.sleep(0.1)
            assert status == "succeeded", status
            done = time.perf_counter() - start
            names = [item["name"] for item in http.get(f"/v1/jobs/{job_id}/plots").json()["items"]]
            count = select(func.count()).select_from(PlotCache).where(PlotCache.job_id == job_id)
            while True:  # the worker's pre-render (worker.tasks.prerender_plots) writes plot_cache rows
                with database.connect() as connection:
                    if connection.scalar(count) >= len(names) or time.perf_counter() - start > done + 120:
                        break
                time.sleep(0.1)
            drawn = time.perf_counter() - start
            print(f"\nthrough seakeep serve (port {port}): succeeded after {done:.2f} s, its {len(names)} plots "
                  f"drawn by the worker {drawn - done:.2f} s later")
            page_start = time.perf_counter()
            page = http.get(f"/admin/jobs/{job_id}")
            html = time.perf_counter() - page_start
            for name in names:
                assert http.get(f"/admin/jobs/{job_id}/plots/{name}.svg").status_code == 200
            print(f"job page cold (first visit, pre-rendered): HTML {html:.3f} s, with its {len(names)} plots "
                  f"{time.perf_counter() - page_start:.3f} s (status {page.status_code})")
            for label, url in (("JSON", f"/v1/jobs/{job_id}/result"), ("CSV", f"/v1/jobs/{job_id}/result?format=csv"),
                               ("netCDF", f"/v1/jobs/{job_id}/result.nc")):
                t = time.perf_counter()
                answer = http.get(url)
                assert answer.status_code == 200, answer.text[:300]
                print(f"download {label:7s} {len(answer.content) / 1e6:7.3f} MB  {time.perf_counter() - t:6.3f} s")
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=30)


def _up(httpx, base: str) -> bool:
    try:
        return httpx.get(f"{base}/healthz", timeout=2).status_code < 500
    except httpx.HTTPError:
        return False


if __name__ == "__main__":
    sys.exit(main())
