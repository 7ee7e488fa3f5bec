"""Plots of the container example: first render and cached render of each, and the job page.

Solves ``examples/container-case.json`` (5 speeds x 4 headings x 27 wavelengths, 2 sea states,
2 points) with the pipeline, stores it as a succeeded job in a fresh embedded (SQLite) database
and then measures, in this process through the app (``api.app.create_app``, ASGI in process):

- the solve itself (``worker.pipeline.run_case``);
- each plot's first render (matplotlib -> SVG, stored in ``plot_cache``) and cached answer, via
  ``GET /v1/jobs/{id}/plots/<name>.svg`` with an admin key;
- the job page's HTML (``GET /admin/jobs/{id}``) and the page with all its plots, cold and cached.

Wall time and this process's CPU time (the second does not grow with other load on the machine).

    .venv/bin/python benchmarks/plots.py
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
    first = cached = first_cpu = 0.0
    print(f"{'plot':32s} {'first (s)':>10s} {'cached (s)':>11s} {'SVG kB':>7s}")
    for item in names:
        url = f"/v1/jobs/{job_id}/plots/{item['name']}.svg"  # the job page's own route would warm them all
        answer, a, a_cpu = _timed(lambda: client.get(url, headers=headers))
        _, b, _ = _timed(lambda: client.get(url, headers=headers))
        assert answer.status_code == 200, answer.text[:300]
        first, cached, first_cpu = first + a, cached + b, first_cpu + a_cpu
        print(f"{item['name']:32s} {a:10.3f} {b:11.4f} {len(answer.content) / 1000:7.1f}")
    print(f"all plots: first render {first:.2f} s wall ({first_cpu:.2f} s cpu), cached {cached:.3f} s")
    page, html_s, _ = _timed(lambda: client.get(f"/admin/jobs/{job_id}", headers=headers))
    assert page.status_code == 200, page.text[:500]
    print(f"job page HTML                      {html_s:6.3f} s  ({len(names)} plots on it)")
    print(f"job page with every plot: cold {html_s + first:.2f} s, cached {html_s + cached:.3f} s "
          "(one request at a time)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
