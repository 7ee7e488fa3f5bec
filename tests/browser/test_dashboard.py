"""The admin dashboard in a real browser (headless Chromium) against a real ``seakeep serve``
and its worker process running the real solver: sign-in, the live job list, the job page with
its plots, cancel, a failed job's error and retry, the engineers' view and the refusals
(forged and expired cookies, cross-site POSTs). Screenshots go to ``tests/artifacts/``.

One module on one server: the jobs run one after another on the single embedded worker, so the
order below is the story a person would see (~1-2 min in all).
"""
from __future__ import annotations

import copy
import json
import re
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[2]
XSS = "<script>alert(1)</script>"
#: poll interval of the pages in these tests, ms (the pages default to 2 s)
POLL = 250


def container(speeds: list[float], headings: list[float], ratios: list[float], name: str | None = None) -> dict:
    case = json.loads((ROOT / "examples" / "container-case.json").read_text())
    case["conditions"] = {"speeds": speeds, "headings_deg": headings, "wavelength_ratios": ratios}
    if name is not None:
        case["hull"]["name"] = name
    return case


#: plots and escaping: 2 speeds x 2 headings x 10 wavelengths, its sea states and points (~1 s)
SMALL = container([0.0, 5.0], [180, 150], [0.3 + 0.2 * i for i in range(10)], name=XSS)
#: the progress bar: a time-domain run with the section coefficients recomputed at every stage
#: (~6 s on the worker, progress written every 0.5 s; a frequency-domain grid of this size runs
#: within one progress write now)
BIG = {**{k: v for k, v in container([0.0], [180], [1.0]).items() if k != "conditions"},
       "analysis": {"kind": "time_domain", "options": {
           "amplitude": 2.0, "omega": 0.5, "heading_deg": 180, "speed": 7.7, "coefficients": "direct",
           "duration": 20.0, "ramp_periods": 1}}}


def _submit(server, case: dict, key: str | None = None) -> str:
    answer = server.api("POST", "/v1/jobs", key, json=case)
    assert answer.status_code == 202, answer.text
    return answer.json()["id"]


def _wait_status(server, job_id: str, statuses: set[str], timeout: float = 120.0) -> str:
    deadline = time.monotonic() + timeout
    while True:
        status = server.api("GET", f"/v1/jobs/{job_id}").json()["status"]
        if status in statuses:
            return status
        assert time.monotonic() < deadline, f"job {job_id} still {status}:\n{server.log.read_text()[-3000:]}"
        time.sleep(0.2)


def _sign_in(page, server, key: str, next_path: str = "/admin") -> None:
    page.goto(f"{server.base}/admin/login?next={next_path}")
    page.fill("#key", key)
    page.click("#sign-in")
    page.wait_for_load_state()


@pytest.fixture(scope="module")
def admin(server, browser):
    """A signed-in operator's page (and the alert dialogs it saw: none may open)."""
    page = browser().new_page()
    dialogs: list[str] = []
    page.on("dialog", lambda d: (dialogs.append(d.message), d.dismiss()))
    page.dialogs = dialogs
    _sign_in(page, server, server.admin_key)
    assert page.url == f"{server.base}/admin"
    return page


@pytest.fixture(scope="module")
def engineer_key(server, admin, shot) -> str:
    """A jobs:read + jobs:write key of owner 'eng', created on the keys page (shown once)."""
    admin.goto(f"{server.base}/admin/keys")
    admin.fill("#create-key input[name=owner]", "eng")
    admin.fill("#create-key input[name=name]", "engineer")
    admin.check("#create-key input[name='scope_jobs:read']")
    admin.check("#create-key input[name='scope_jobs:write']")
    admin.click("#create-key button[type=submit]")
    key = admin.inner_text("#new-key").strip()
    assert key.startswith("sk_")
    shot(admin, "keys")
    admin.goto(f"{server.base}/admin/keys")  # shown once: not on the page again
    assert key not in admin.content()
    return key


def test_overview_shows_status_counts_queue_and_revision(server, admin, shot):
    admin.goto(f"{server.base}/admin")
    assert admin.inner_text("#db-revision").strip() == "0005" or re.fullmatch(r"\d{4}", admin.inner_text("#db-revision").strip())
    assert admin.inner_text("#queue-depth").strip().isdigit()
    assert {c.get_attribute("data-status") for c in admin.query_selector_all("#by-status td.num")} == {
        "queued", "running", "succeeded", "failed", "cancelled"}
    shot(admin, "overview")


def test_live_list_follows_a_job_from_queued_to_succeeded_without_a_reload(server, admin, browser, shot):
    admin.goto(f"{server.base}/admin/jobs?poll={POLL}")
    admin.evaluate("window.__loaded_once = true")  # gone if the page reloads
    small = _submit(server, SMALL)  # runs first: the big job waits behind it
    admin.small_job = small  # the job page tests below use it
    big = _submit(server, BIG)
    behind = _submit(server, container([0.0], [180], [0.5, 1.0, 1.5]))  # queued behind the big one
    samples: list[tuple[str, float]] = []
    cancelled = False
    deadline = time.monotonic() + 150
    while True:
        row = admin.query_selector(f"tr[data-job-id='{big}']")
        if row is not None:
            status = row.get_attribute("data-status")
            progress = float(row.query_selector("[role=progressbar]").get_attribute("aria-valuenow"))
            if not samples or samples[-1] != (status, progress):
                samples.append((status, progress))
            if status == "running" and not cancelled:  # cancel the queued job from its page meanwhile
                other = browser_page_of(admin)
                other.goto(f"{server.base}/admin/jobs/{behind}")
                other.click("#cancel")
                assert other.inner_text("#job-status") == "cancelled"
                shot(other, "job-cancelled")
                other.close()
                cancelled = True
            if status == "succeeded":
                break
        assert time.monotonic() < deadline, f"big job never succeeded: {samples}"
        admin.wait_for_timeout(POLL / 2)
    print(f"list page samples of the big job (status, progress): {samples}")
    statuses = [s for s, _ in samples]
    assert statuses[0] == "queued" and "running" in statuses and statuses[-1] == "succeeded"
    assert statuses.index("running") < statuses.index("succeeded")
    running = [p for s, p in samples if s == "running"]
    assert len(running) >= 2 and running == sorted(running) and running[-1] > running[0], samples
    assert admin.evaluate("window.__loaded_once === true")  # the same page all along
    assert cancelled and server.api("GET", f"/v1/jobs/{behind}").json()["status"] == "cancelled"
    # the hull named <script>alert(1)</script> is text in the list, and no script ran
    assert admin.inner_text(f"tr[data-job-id='{small}'] td.hull") == XSS
    assert admin.dialogs == []
    shot(admin, "jobs")


def browser_page_of(page):
    """Another tab of the same signed-in context."""
    return page.context.new_page()


def test_list_filters_by_status_kind_and_owner(server, admin):
    admin.goto(f"{server.base}/admin/jobs?poll={POLL}")
    admin.select_option("#filters select[name=status]", "cancelled")
    admin.click("#filters button[type=submit]")
    admin.wait_for_function("() => [...document.querySelectorAll('#job-list tbody tr[data-status]')]"
                            ".every(r => r.dataset.status === 'cancelled') && "
                            "document.querySelectorAll('#job-list tbody tr[data-status]').length === 1")
    admin.select_option("#filters select[name=status]", "")
    admin.fill("#filters input[name=owner]", "nobody")
    admin.click("#filters button[type=submit]")
    admin.wait_for_function("() => document.querySelectorAll('#job-list tbody tr[data-status]').length === 0")


def test_job_page_shows_the_case_the_results_and_every_plot(server, admin, shot):
    job = admin.small_job
    timings = []
    for visit in ("first", "cached"):
        start = time.perf_counter()
        admin.goto(f"{server.base}/admin/jobs/{job}", wait_until="load")  # load: every image is in
        timings.append(time.perf_counter() - start)
    print(f"job page open (load event: HTML and the first two plots): first {timings[0]:.2f} s, "
          f"again {timings[1]:.2f} s")
    assert admin.inner_text("#hull-name") == XSS and admin.dialogs == []
    assert "container-175" not in admin.inner_text("#case")
    assert "heave" in admin.inner_text("#peaks") and "σ" in admin.inner_text("#resistance-peak")
    assert "hs5-tp8" in admin.inner_text("#sea-states")
    images = admin.query_selector_all("#plots img")
    names = [img.get_attribute("data-plot") for img in images]
    assert "rao-heave" in names and "sea-state-hs5-tp8" in names and len(names) >= 10
    for img in images:  # plots below the first two load when scrolled to (loading=lazy)
        img.scroll_into_view_if_needed()
        img.wait_for_element_state("visible")
    admin.wait_for_function("() => [...document.querySelectorAll('#plots img')].every(i => i.complete)", timeout=90_000)
    sizes = admin.evaluate("() => [...document.querySelectorAll('#plots img')].map(i => [i.complete, i.naturalWidth, i.naturalHeight])")
    assert all(done and w > 0 and h > 0 for done, w, h in sizes), sizes
    for link in admin.query_selector_all("a.download"):  # JSON, CSV, netCDF
        start = time.perf_counter()
        answer = admin.request.get(server.base + link.get_attribute("href"), timeout=120_000)
        assert answer.status == 200 and answer.body(), (link.get_attribute("href"), answer.status)
        print(f"download {link.get_attribute('data-format')}: {len(answer.body())} bytes in "
              f"{time.perf_counter() - start:.2f} s")
    shot(admin, "job")


def test_a_failed_job_shows_its_error_and_runs_again_on_retry(server, admin, shot):
    job = _submit(server, container([0.0], [180], [0.6, 0.9]))
    _wait_status(server, job, {"succeeded"})
    # the worker's record of a failure, as lifecycle.fail writes it (a real failing case is refused at submission)
    error = {"type": "urn:seakeep:problem:solver-error", "title": "Solver error",
             "detail": "station 7: the section solver did not converge at draft 9.5 m", "pointer": "/hull/stations/7"}
    server.sql("UPDATE jobs SET status='failed', error=?, progress_message='failed' WHERE id=?", json.dumps(error), job)
    server.sql("DELETE FROM results WHERE job_id=?", job)
    admin.goto(f"{server.base}/admin/jobs/{job}?poll={POLL}")
    assert admin.inner_text("#job-error h2") == "Solver error"
    assert "did not converge" in admin.inner_text("#job-error") and "Traceback" not in admin.content()
    shot(admin, "job-failed")
    admin.click("#retry")
    # the page polls, then reloads itself when the job has finished: the server-rendered status
    admin.wait_for_selector("#job[data-status=succeeded]", timeout=90_000)
    admin.wait_for_load_state()
    assert admin.query_selector("#job-error") is None and admin.query_selector("#plots img") is not None
    assert server.api("GET", f"/v1/jobs/{job}").json()["status"] == "succeeded"


def test_an_engineer_sees_only_its_own_job_page(server, browser, admin, engineer_key, shot):
    own = _submit(server, container([0.0], [180], [0.7, 1.1]), key=engineer_key)
    _wait_status(server, own, {"succeeded"})
    page = browser().new_page()
    _sign_in(page, server, engineer_key)
    assert page.url.endswith("/admin/mine") and own[:8] in page.inner_text("table.jobs")
    page.goto(f"{server.base}/admin/jobs/{own}")
    assert page.inner_text("#job-status") == "succeeded" and page.query_selector("#retry") is None
    shot(page, "engineer-job")
    page.goto(f"{server.base}/admin/jobs/{admin.small_job}")  # another owner's job
    assert "404" in page.inner_text("#problem-title") and XSS not in page.inner_text("main")
    for path in ("/admin", "/admin/jobs", "/admin/keys"):
        response = page.goto(server.base + path)
        assert response.status == 403, path
        assert "needs an API key with the scope 'admin'" in page.inner_text("#problem-detail")
    shot(page, "engineer-refused")
    assert page.request.get(f"{server.base}/admin/api/jobs").status == 403


def test_forged_and_expired_cookies_are_refused(server, browser, shot):
    page = browser().new_page()
    page.context.add_cookies([{"name": "seakeep_session", "value": "forged-token", "domain": "127.0.0.1",
                               "path": "/admin", "httpOnly": True, "sameSite": "Strict"}])
    page.goto(f"{server.base}/admin")
    assert "/admin/login" in page.url and "not valid" in page.inner_text("#reason")
    shot(page, "login-refused")
    _sign_in(page, server, server.admin_key)
    assert page.url == f"{server.base}/admin"
    server.sql("UPDATE admin_sessions SET expires_at='2000-01-01 00:00:00.000000'")
    page.goto(f"{server.base}/admin/jobs")
    assert "/admin/login" in page.url


def test_cross_site_posts_are_refused(server, browser, admin):
    """A page of another site posts a form to the dashboard: the SameSite=Strict cookie stays home
    (401, no key made); the same POST with the cookie and a valid token but a foreign Origin is 403."""
    page = browser().new_page()
    _sign_in(page, server, server.admin_key)
    page.goto(f"{server.base}/admin/keys")
    csrf = page.get_attribute("#create-key input[name=csrf_token]", "value")
    form = (f"<form id=f method=post action='{server.base}/admin/keys'><input name=csrf_token value='{csrf}'>"
            "<input name=owner value=mallory><input name=scope_admin value=1></form>"
            "<script>document.getElementById('f').submit()</script>")
    page.route("http://evil.test/**", lambda route: route.fulfill(status=200, content_type="text/html", body=form))
    with page.expect_navigation():
        page.goto("http://evil.test/")
    assert page.url.startswith(server.base) and "401" in (page.content() + str(page.evaluate("document.body.innerText")))
    answer = page.request.post(f"{server.base}/admin/keys", form={"csrf_token": csrf, "owner": "mallory",
                                                                   "scope_admin": "1"},
                               headers={"Origin": "http://evil.test"})
    assert answer.status == 403 and "Cross-site" in answer.text()
    owners = [k["owner"] for k in server.api("GET", "/v1/admin/keys").json()]
    assert "mallory" not in owners
