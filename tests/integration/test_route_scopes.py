"""Every route of the app with the scope it needs: the table below must list exactly the app's
routes (a new route fails here until it is given a scope), and each protected route refuses a
caller without a key (401) and a key without its scope (403), on PostgreSQL. The dashboard
(``/admin``) adds no new way in: its pages and JSON are in the table like the API's routes."""
from __future__ import annotations

import re

import pytest

pytestmark = pytest.mark.integration

PUBLIC = None
ANY_KEY = "any valid key"
#: (method, path) -> the scope it needs (PUBLIC: none; ANY_KEY: a key, of any scope). Admin keys have every scope.
ROUTES: dict[tuple[str, str], str | None] = {
    ("GET", "/openapi.json"): PUBLIC, ("GET", "/docs"): PUBLIC, ("GET", "/docs/oauth2-redirect"): PUBLIC,
    ("GET", "/redoc"): PUBLIC, ("GET", "/healthz"): PUBLIC, ("GET", "/readyz"): PUBLIC, ("GET", "/metrics"): PUBLIC,
    ("POST", "/v1/hulls"): "jobs:write", ("GET", "/v1/hulls"): "jobs:read", ("GET", "/v1/hulls/{hull_id}"): "jobs:read",
    ("POST", "/v1/jobs"): "jobs:write", ("GET", "/v1/jobs"): "jobs:read",
    ("GET", "/v1/jobs/{job_id}"): "jobs:read", ("POST", "/v1/jobs/{job_id}/cancel"): "jobs:write",
    ("GET", "/v1/jobs/{job_id}/result"): "jobs:read", ("GET", "/v1/jobs/{job_id}/plots"): "jobs:read",
    ("GET", "/v1/jobs/{job_id}/plots/{name}.svg"): "jobs:read",
    ("POST", "/v1/admin/keys"): "admin", ("GET", "/v1/admin/keys"): "admin",
    ("POST", "/v1/admin/keys/{prefix}/revoke"): "admin", ("POST", "/v1/admin/jobs/{job_id}/retry"): "admin",
    # the dashboard: sign-in and its static files are public, every other page needs a key
    ("GET", "/admin/login"): PUBLIC, ("POST", "/admin/login"): PUBLIC, ("GET", "/admin/static"): PUBLIC,
    ("POST", "/admin/logout"): ANY_KEY, ("GET", "/admin/mine"): "jobs:read",
    ("GET", "/admin"): "admin", ("GET", "/admin/jobs"): "admin", ("GET", "/admin/api/jobs"): "admin",
    ("GET", "/admin/keys"): "admin", ("POST", "/admin/keys"): "admin", ("POST", "/admin/keys/{prefix}/revoke"): "admin",
    ("POST", "/admin/jobs/{job_id}/retry"): "admin",
    ("GET", "/admin/jobs/{job_id}"): "jobs:read", ("GET", "/admin/api/jobs/{job_id}"): "jobs:read",
    ("GET", "/admin/jobs/{job_id}/plots/{name}.svg"): "jobs:read", ("GET", "/admin/jobs/{job_id}/result"): "jobs:read",
    ("POST", "/admin/jobs/{job_id}/cancel"): "jobs:write",
    ("GET", "/v1/jobs/{job_id}/result.nc"): "jobs:read",
    # lookup tables (issue 11): a key of the routing tools reads them, nothing else
    ("GET", "/v1/lookup-tables"): "lookups:read", ("GET", "/v1/lookup-tables/{table_id}"): "lookups:read",
    ("POST", "/v1/lookup-tables/{table_id}/query"): "lookups:read",
    ("GET", "/v1/lookup-tables/{table_id}/table.nc"): "lookups:read",
    ("GET", "/v1/lookup-tables/{table_id}/table.csv"): "lookups:read",
}
#: a key with a scope the route does not need (so every protected route must refuse it)
OTHER_SCOPE = "lookups:read"


def _other_scope(scope: str) -> str:
    return "jobs:write" if scope == OTHER_SCOPE else OTHER_SCOPE


def _app_routes(app) -> set[tuple[str, str]]:
    out = set()
    for route in app.routes:
        contexts = route.effective_route_contexts() if hasattr(route, "effective_route_contexts") else [route]
        for r in contexts:
            for method in getattr(r, "methods", None) or {"GET"}:  # a mount (static files) has none
                if method != "HEAD":
                    out.add((method, r.path))
    return out


def _url(path: str) -> str:
    return re.sub(r"\{[a-z_]+\}", "x0", path)


def test_the_table_lists_every_route_of_the_app(settings_pg):
    from api.app import create_app

    assert _app_routes(create_app(settings_pg)) == set(ROUTES)


@pytest.mark.parametrize(("method", "path"), [k for k, scope in ROUTES.items() if scope is not PUBLIC])
def test_a_protected_route_refuses_no_key_and_a_key_without_its_scope(api_client, make_key, method, path):
    url = _url(path)
    anonymous = api_client.request(method, url, headers={"Accept": "application/json"}, follow_redirects=False)
    assert anonymous.status_code == 401, (method, path, anonymous.text)
    if ROUTES[(method, path)] == ANY_KEY:
        return
    other = {"Authorization": f"Bearer {make_key([_other_scope(ROUTES[(method, path)])])}",
             "Accept": "application/json"}
    refused = api_client.request(method, url, headers=other, follow_redirects=False)
    assert refused.status_code == 403, (method, path, refused.text)
    assert refused.headers["content-type"].startswith("application/problem+json")


def test_a_dashboard_page_sends_a_browser_without_a_session_to_sign_in(api_client):
    answer = api_client.get("/admin/jobs", headers={"Accept": "text/html"}, follow_redirects=False)
    assert answer.status_code == 303 and answer.headers["location"].startswith("/admin/login?next=%2Fadmin%2Fjobs")


def test_an_admin_page_escapes_user_strings(api_client, admin_key, make_key, make_case):
    """A hull named <script>alert(1)</script> is text on the list's JSON and the job page."""
    case = make_case(omegas=[0.61])
    case["hull"]["name"] = "<script>alert(1)</script>"
    writer = {"Authorization": f"Bearer {make_key()}"}
    job_id = api_client.post("/v1/jobs", json=case, headers=writer).json()["id"]
    admin = {"Authorization": f"Bearer {admin_key}", "Accept": "text/html"}
    page = api_client.get(f"/admin/jobs/{job_id}", headers=admin)
    assert page.status_code == 200
    assert "<script>alert(1)</script>" not in page.text and "&lt;script&gt;alert(1)&lt;/script&gt;" in page.text
    assert "script-src 'self'" in page.headers["content-security-policy"]
