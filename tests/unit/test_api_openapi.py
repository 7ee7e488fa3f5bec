"""The committed openapi/openapi.json is what the app generates, and documents the conventions."""
from __future__ import annotations

import json

from api.openapi_export import DEFAULT_PATH, openapi_document, render


def test_committed_openapi_is_not_stale():
    committed = DEFAULT_PATH.read_text(encoding="utf-8")
    assert committed == render(), "openapi/openapi.json is stale: run `seakeep openapi` and commit it"


def test_openapi_documents_units_headings_and_problem_details():
    doc = openapi_document()
    text = doc["info"]["description"]
    for phrase in ("SI units", "180 = head seas", "application/problem+json", "Idempotency-Key"):
        assert phrase in text
    schemas = doc["components"]["schemas"]
    assert "(m)" in schemas["HullIn"]["properties"]["draft"]["description"]
    assert "rad/s" in json.dumps(schemas["ConditionsIn"]["properties"]["omegas"])
    post_jobs = doc["paths"]["/v1/jobs"]["post"]["responses"]
    assert "application/problem+json" in post_jobs["422"]["content"]


def test_openapi_documents_headers_and_only_the_problems_each_route_answers():
    paths = openapi_document()["paths"]
    post_jobs = paths["/v1/jobs"]["post"]["responses"]
    # an unknown hull_id is a 422: POST /v1/jobs never answers 404
    assert "404" not in post_jobs and {"400", "401", "403", "409", "413", "415", "422"} <= set(post_jobs)
    for code in ("200", "202"):
        assert "Location" in post_jobs[code]["headers"]
    assert "Location" in paths["/v1/hulls"]["post"]["responses"]["201"]["headers"]
    assert "Retry-After" in post_jobs["409"]["headers"]
    for path, operations in paths.items():
        for method, operation in operations.items():
            if "401" in operation["responses"]:
                assert "WWW-Authenticate" in operation["responses"]["401"]["headers"], (method, path)
    for path in ("/v1/jobs", "/v1/hulls", "/v1/admin/keys"):
        assert "404" not in paths[path]["get"]["responses"] and "404" not in paths[path]["post"]["responses"]
        assert "415" in paths[path]["post"]["responses"]
    for path in ("/v1/jobs/{job_id}", "/v1/hulls/{hull_id}", "/v1/jobs/{job_id}/result"):
        assert "404" in paths[path]["get"]["responses"]
    ready = paths["/readyz"]["get"]["responses"]["503"]["content"]["application/problem+json"]
    assert ready["schema"]["$ref"] == "#/components/schemas/ReadinessProblemDoc"
    assert "checks" in openapi_document()["components"]["schemas"]["ReadinessProblemDoc"]["properties"]


def test_post_jobs_documents_crash_safe_keys_and_the_legacy_409():
    # the key is recorded in the job's transaction (a retry after a crash replays the job); the 409
    # remains only for an older release's unanswered claim, for at most IN_FLIGHT_STALE_S
    from api.jobs.idempotency import IN_FLIGHT_STALE_S, RETRY_AFTER_S

    post_jobs = openapi_document()["paths"]["/v1/jobs"]["post"]
    assert "also after the API crashed" in post_jobs["description"]
    assert f"{IN_FLIGHT_STALE_S:g} s" in post_jobs["description"]
    assert str(RETRY_AFTER_S) in post_jobs["responses"]["409"]["headers"]["Retry-After"]["description"]
