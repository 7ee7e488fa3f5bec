"""Every kind of bad input answers RFC 9457 problem+json pointing at the field, and changes nothing.

Each case posts one defective body and checks: the status, the media type, the problem members,
the JSON pointer of the offending field, and that no row was written (counts before == after).
"""
from __future__ import annotations

import base64
import json
import math

import pytest

pytestmark = pytest.mark.integration


def _case(make_case, edit):
    case = make_case()
    edit(case)
    return case


def _set(path, value):
    def edit(doc):
        *parents, last = path
        for key in parents:
            doc = doc[key]
        doc[last] = value
    return edit


# (name, body builder(make_case) -> bytes, expected status, expected pointer or None)
BAD_INPUTS = [
    ("malformed JSON", lambda mk: b'{"hull": {"lpp": 10,', 400, None),
    ("NaN draft", lambda mk: json.dumps(_case(mk, _set(["hull", "draft"], math.nan))).encode(), 422, "/hull/draft"),
    ("Infinity in an offset", lambda mk: json.dumps(_case(mk, _set(["hull", "stations", 1, "offsets", 2, 1], math.inf))).encode(),
     422, "/hull/stations/1/offsets/2/1"),
    ("negative draft", lambda mk: json.dumps(_case(mk, _set(["hull", "draft"], -1.0))).encode(), 422, "/hull/draft"),
    ("offsets not ordered keel to deck",
     lambda mk: json.dumps(_case(mk, _set(["hull", "stations", 1, "offsets"], [[0, 0], [1, 2], [1, 0.5]]))).encode(),
     422, "/hull/stations/1/offsets/2"),
    ("station outside the hull length", lambda mk: json.dumps(_case(mk, _set(["hull", "stations", 2, "x"], 40.0))).encode(),
     422, "/hull/stations/2/x"),
    ("stations not aft to forward", lambda mk: json.dumps(_case(mk, _set(["hull", "stations", 2, "x"], 4.0))).encode(),
     422, "/hull/stations/2/x"),
    ("too many frequencies", lambda mk: json.dumps(_case(mk, _set(["conditions", "omegas"], [0.1 + 0.001 * i for i in range(501)]))).encode(),
     422, "/conditions/omegas"),
    ("unknown analysis kind", lambda mk: json.dumps(_case(mk, _set(["analysis", "kind"], "cfd"))).encode(), 422, "/analysis/kind"),
    ("both omegas and wavelength_ratios",
     lambda mk: json.dumps(_case(mk, _set(["conditions", "wavelength_ratios"], [1.0]))).encode(), 422, "/conditions/wavelength_ratios"),
    ("missing hull", lambda mk: json.dumps({k: v for k, v in mk().items() if k not in ("hull", "mass")}).encode(), 422, "/hull"),
    ("heading out of range", lambda mk: json.dumps(_case(mk, _set(["conditions", "headings_deg"], [180, 400]))).encode(),
     422, "/conditions/headings_deg/1"),
    ("unknown hull_id", lambda mk: json.dumps({**{k: v for k, v in mk().items() if k not in ("hull", "mass")},
                                               "hull_id": "no-such-hull"}).encode(), 422, "/hull_id"),
    ("unknown top-level field", lambda mk: json.dumps({**mk(), "sea_state": []}).encode(), 422, "/sea_state"),
    ("waterline above the deck", lambda mk: json.dumps(_case(mk, _set(["hull", "draft"], 3.0))).encode(), 422, "/hull/draft"),
    ("NaN inside analysis options", lambda mk: json.dumps(_case(mk, _set(["analysis", "options"], {"dt": math.nan}))).encode(),
     422, "/analysis/options/dt"),
    ("wave frequency not positive", lambda mk: json.dumps(_case(mk, _set(["conditions", "omegas"], [0.5, 0.0]))).encode(),
     422, "/conditions/omegas/1"),
    # found by hand and by schemathesis (each was accepted, or answered with the wrong words, before)
    ("1e308 length between perpendiculars", lambda mk: json.dumps(_case(mk, _set(["hull", "lpp"], 1e308))).encode(),
     422, "/hull/lpp"),
    ("1e308 wave frequency", lambda mk: json.dumps(_case(mk, _set(["conditions", "omegas"], [0.5, 1e308]))).encode(),
     422, "/conditions/omegas/1"),
    ("1e308 mass", lambda mk: json.dumps(_case(mk, _set(["mass", "mass"], 1e308))).encode(), 422, "/mass/mass"),
    ("1e308 half-breadth", lambda mk: json.dumps(_case(mk, _set(["hull", "stations", 1, "offsets", 1, 0], 1e308))).encode(),
     422, "/hull/stations/1/offsets/1/0"),
    ("a string where the draft goes", lambda mk: json.dumps(_case(mk, _set(["hull", "draft"], "1.0"))).encode(),
     422, "/hull/draft"),
    ("true where a speed goes", lambda mk: json.dumps(_case(mk, _set(["conditions", "speeds"], [True]))).encode(),
     422, "/conditions/speeds/0"),
    ("empty stations list", lambda mk: json.dumps(_case(mk, _set(["hull", "stations"], []))).encode(), 422, "/hull/stations"),
    ("duplicate station x", lambda mk: json.dumps(_case(mk, _set(["hull", "stations", 1, "x"], 0.0))).encode(),
     422, "/hull/stations/1/x"),
    ("offsets of a single point", lambda mk: json.dumps(_case(mk, _set(["hull", "stations", 1, "offsets"], [[1.0, 0.0]]))).encode(),
     422, "/hull/stations/1/offsets"),
    ("NUL character in the hull name", lambda mk: json.dumps(_case(mk, _set(["hull", "name"], "box\u0000"))).encode(),
     422, "/hull/name"),
    ("NUL character inside analysis options", lambda mk: json.dumps(_case(mk, _set(["analysis", "options"], {"note": "a\u0000"}))).encode(),
     422, "/analysis/options/note"),
    ("analysis options nested 500 deep",
     lambda mk: json.dumps(_case(mk, _set(["analysis", "options"], {}))).replace('"options": {}', '"options": {"n": ' + "[" * 500 + "]" * 500 + "}").encode(),
     422, "/analysis/options/n/" + "/".join(["0"] * 15)),
    ("JSON nested deeper than the parser goes", lambda mk: b'{"hull": ' + b"[" * 100_000 + b"]" * 100_000 + b"}", 400, None),
    ("lone surrogate in the hull name",
     lambda mk: json.dumps(_case(mk, _set(["hull", "name"], "box"))).replace('"box"', '"\\ud800box"').encode(), 422, "/hull/name"),
    ("empty hull_id", lambda mk: json.dumps({**{k: v for k, v in mk().items() if k not in ("hull", "mass")}, "hull_id": ""}).encode(),
     422, "/hull_id"),
    ("conditions null for a frequency-domain case", lambda mk: json.dumps(_case(mk, _set(["conditions"], None))).encode(),
     422, "/conditions"),
    ("sea state peak period 5e-324 s (ZeroDivisionError in the steepness check: a 500 before)",
     lambda mk: json.dumps({**mk(), "sea_states": [{"name": "s", "spectrum": "jonswap", "hs": 1.0, "tp": 5e-324}]}).encode(),
     422, "/sea_states/0/tp"),
    ("a JSON array instead of a case", lambda mk: json.dumps([mk()]).encode(), 422, ""),
    # review round 2: request sizes of sea states and points
    ("51 sea states", lambda mk: json.dumps({**mk(), "sea_states": [_SEA] * 51}).encode(), 422, "/sea_states"),
    ("51 points", lambda mk: json.dumps({**mk(), "points": [_POINT] * 51}).encode(), 422, "/points"),
    ("30 sea states x 30 points = 900 > 500", lambda mk: json.dumps(
        {**mk(), "sea_states": [_SEA] * 30, "points": [_POINT] * 30}).encode(), 422, "/points"),
    # lookup_table options are checked with their pointers (issue 11)
    ("lookup_table Tp not increasing", lambda mk: json.dumps(_case(mk, _set(["analysis"], {
        "kind": "lookup_table", "options": {"tp": [8.0, 7.0]}}))).encode(), 422, "/analysis/options/tp/1"),
    ("lookup_table heading beyond 180", lambda mk: json.dumps(_case(mk, _set(["analysis"], {
        "kind": "lookup_table", "options": {"headings_deg": [0.0, 190.0]}}))).encode(), 422,
     "/analysis/options/headings_deg/1"),
    ("a zero-breadth hull (every y = 0) floats nothing", lambda mk: json.dumps(_case(mk, _zero_breadth)).encode(),
     422, "/hull/stations"),
    # review round 3: each was a 202 that failed in the worker (or was stored silently)
    ("a lone surrogate inside analysis options (JSONB refuses it)",
     lambda mk: json.dumps(_case(mk, _set(["analysis", "options"], {"note": "x"}))).replace('"x"', '"\\ud800"').encode(),
     422, "/analysis/options/note"),
    ("a lone surrogate in an option name",
     lambda mk: json.dumps(_case(mk, _set(["analysis", "options"], {"x": 1}))).replace('"x"', '"\\udc00"').encode(),
     422, "/analysis/options"),
    ("a wave frequency of 1e-300 rad/s", lambda mk: json.dumps(_case(mk, _set(["conditions", "omegas"], [1e-300, 2.0]))).encode(),
     422, "/conditions/omegas/0"),
    ("a wavelength ratio of 1e-300 (a frequency of 1e150 rad/s)", lambda mk: json.dumps(
        {**mk(), "conditions": {"speeds": [0.0], "headings_deg": [180], "wavelength_ratios": [1e-300]}}).encode(),
     422, "/conditions/wavelength_ratios/0"),
    ("a repeated wave frequency", lambda mk: json.dumps(_case(mk, _set(["conditions", "omegas"], [3.0, 3.0, 2.0]))).encode(),
     422, "/conditions/omegas/1"),
    ("a repeated speed", lambda mk: json.dumps(_case(mk, _set(["conditions", "speeds"], [1.0, 1.0]))).encode(),
     422, "/conditions/speeds/1"),
    ("a repeated heading", lambda mk: json.dumps(_case(mk, _set(["conditions", "headings_deg"], [180, 150, 150]))).encode(),
     422, "/conditions/headings_deg/2"),
    ('force "yes"', lambda mk: json.dumps({**mk(), "force": "yes"}).encode(), 422, "/force"),
    ("force 1", lambda mk: json.dumps({**mk(), "force": 1}).encode(), 422, "/force"),
    ("5 m of water under waves 246 m long", lambda mk: json.dumps({**mk(), "environment": {"depth": 5.0}}).encode(),
     422, "/environment/depth"),
    ("two points with one name (sea states use them)", lambda mk: json.dumps(
        {**mk(), "points": [_POINT, {**_POINT, "x": 8.0}], "sea_states": [_SEA]}).encode(), 422, "/points/1/name"),
    ("a criterion without a response", lambda mk: json.dumps(
        {**_case(mk, _set(["analysis", "options"], {"criteria": [{"foo": "bar"}]})), "sea_states": [_SEA]}).encode(),
     422, "/analysis/options/criteria/0/response"),
]

_SEA = {"name": "s", "hs": 2.0, "tp": 8.0}
_POINT = {"name": "bow", "x": 9.0, "z": 2.0}


def _zero_breadth(case):
    for station in case["hull"]["stations"]:
        station["offsets"] = [[0.0, 0.0], [0.0, 1.0], [0.0, 2.0]]


def _options(kind, **options):
    """A case of ``kind`` with these analysis options (time-domain and flare defaults filled in)."""
    base = {"time_domain": {"amplitude": 0.1, "omega": 1.0},
            "flare_study": {"amplitudes": [0.1], "omegas": [1.0]}}.get(kind, {})
    return _set(["analysis"], {"kind": kind, "options": {**base, **options}})


# (options kind, options, pointer below /analysis/options): each value used to be accepted with
# 202 and then fail inside the worker as an internal error (review round 2, t2.py)
BAD_OPTIONS = [
    ("frequency_domain", {"section_method": "nope"}, "section_method"),
    ("frequency_domain", {"roll_damping": "abc"}, "roll_damping"),
    ("frequency_domain", {"roll_damping": {"method": "magic"}}, "roll_damping/method"),
    ("frequency_domain", {"roll_damping": {"method": "fraction", "fraction": 1.5}}, "roll_damping/fraction"),
    ("frequency_domain", {"roll_damping": {"method": "fraction"}}, "roll_damping/fraction"),
    ("frequency_domain", {"roll_damping": {"bilge_keels": {"length": -1.0, "breadth": 0.2}}},
     "roll_damping/bilge_keels/length"),
    ("frequency_domain", {"wave_amplitude": "x"}, "wave_amplitude"),
    ("frequency_domain", {"wave_amplitude": 0.0}, "wave_amplitude"),
    ("frequency_domain", {"lateral_floor": "zz"}, "lateral_floor"),
    ("frequency_domain", {"lateral_floor": -0.1}, "lateral_floor"),
    ("frequency_domain", {"added_resistance_methods": 5}, "added_resistance_methods"),
    ("frequency_domain", {"added_resistance_methods": ["salvesen", "holtrop"]}, "added_resistance_methods/1"),
    ("frequency_domain", {"calm_water": {"speeds": [1.0], "resistance": [1.0], "eta_d": "a"}}, "calm_water/eta_d"),
    ("frequency_domain", {"calm_water": {"speeds": [1.0], "resistance": [1.0], "eta_d": 1.2}}, "calm_water/eta_d"),
    ("frequency_domain", {"calm_water": {"speeds": [2.0, 1.0], "resistance": [1.0, 2.0], "eta_d": 0.7}},
     "calm_water/speeds"),
    ("frequency_domain", {"calm_water": {"speeds": [1.0, 2.0], "resistance": [1.0], "eta_d": 0.7}},
     "calm_water/resistance"),
    ("frequency_domain", {"calm_water": {"speeds": [1.0], "resistance": [-1.0], "eta_d": 0.7}},
     "calm_water/resistance/0"),
    ("frequency_domain", {"include_sections": "yes"}, "include_sections"),
    ("frequency_domain", {"include_spectra": 1}, "include_spectra"),
    ("frequency_domain", {"transom_terms": "true"}, "transom_terms"),
    ("time_domain", {"amplitude": None}, "amplitude"),
    ("time_domain", {"amplitude": -0.1}, "amplitude"),
    ("time_domain", {"omega": 0.0}, "omega"),
    ("time_domain", {"duration": -1.0}, "duration"),
    ("time_domain", {"duration": 1.0e6}, "duration"),
    ("time_domain", {"dt": 0.0}, "dt"),
    ("time_domain", {"duration": 3000.0, "dt": 0.001}, "dt"),  # 3 million steps
    ("time_domain", {"speed": -1.0}, "speed"),
    ("time_domain", {"heading_deg": 400.0}, "heading_deg"),
    ("time_domain", {"max_points": "a"}, "max_points"),
    ("time_domain", {"max_points": 1}, "max_points"),
    ("time_domain", {"section_method": "panel"}, "section_method"),
    ("flare_study", {"amplitudes": []}, "amplitudes"),
    ("flare_study", {"omegas": [1.0, -1.0]}, "omegas/1"),
    ("flare_study", {"flare_deg": [5.0, 60.0]}, "flare_deg/1"),
    # (original + 1 flare) x 11 amplitudes x 10 omegas = 220 time-domain runs > 200
    ("flare_study", {"amplitudes": [0.1] * 11, "omegas": [1.0] * 10, "flare_deg": [5.0]}, "flare_deg"),
    # review round 3: the solver refused these only in the worker (omega 1 rad/s: a 6.3 s period,
    # the ramp lasts 5 periods, so a run needs 37.7 s)
    ("time_domain", {"duration": 3.0}, "duration"),
    ("time_domain", {"ramp_periods": 200.0}, "duration"),  # the default 100 periods end within the ramp
    ("time_domain", {"heading_deg": 90.0}, "heading_deg"),
    ("time_domain", {"heading_deg": 0.0, "speed": 9.5}, "omega"),  # all but keeping pace with 9.8 m/s waves
    ("time_domain", {"omega": 1e-300}, "omega"),
    ("flare_study", {"duration": 3.0}, "duration"),
    ("flare_study", {"omegas": [1.0, 1e-4]}, "omegas/1"),
]


@pytest.mark.parametrize("kind, options, pointer", BAD_OPTIONS,
                         ids=[f"{k}-{p}-{json.dumps(o)[:40]}" for k, o, p in BAD_OPTIONS])
def test_bad_analysis_options_are_422_at_the_option_and_write_nothing(
        api_client, auth, make_case, row_counts, kind, options, pointer):
    before = row_counts()
    r = api_client.post("/v1/jobs", json=_case(make_case, _options(kind, **options)), headers=auth)
    assert r.status_code == 422, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    assert [e["pointer"] for e in r.json()["errors"]] == [f"/analysis/options/{pointer}"], r.json()
    assert row_counts() == before


def test_good_and_unknown_analysis_options_are_accepted(api_client, auth, make_case):
    # the known options in range pass, and names no kind knows pass through (test seams use them)
    good = [("frequency_domain", {"section_method": "lewis", "wave_amplitude": 0.5, "lateral_floor": None,
                                  "roll_damping": {"method": "ikeda", "bilge_keels": {"length": 3.0, "breadth": 0.2}},
                                  "added_resistance_methods": ["salvesen", "combined"], "include_sections": True,
                                  "calm_water": {"speeds": [0.0, 1.0], "resistance": [0.0, 10.0], "eta_d": 1.0},
                                  "some_seam": {"anything": [1, "x"]}}),
            # omega 1 rad/s: a 6.3 s period, the default ramp of 5 periods and one period to analyse
            ("time_domain", {"duration": 40.0, "dt": 0.05, "heading_deg": 180.0, "max_points": 200}),
            ("flare_study", {"amplitudes": [0.1, 0.2], "omegas": [1.0], "flare_deg": [-5.0, 10.0]})]
    for kind, options in good:
        r = api_client.post("/v1/jobs", json=_case(make_case, _options(kind, **options)), headers=auth)
        assert r.status_code == 202, (kind, r.text)
        assert r.json()["kind"] == kind


@pytest.mark.parametrize("name, body, status, pointer", BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS])
def test_bad_input_is_a_problem_pointing_at_the_field_and_writes_nothing(
        api_client, auth, make_case, row_counts, name, body, status, pointer):
    before = row_counts()
    r = api_client.post("/v1/jobs", content=body(make_case),
                        headers={**auth, "Content-Type": "application/json"})
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    problem = r.json()
    assert {"type", "title", "status", "detail", "instance"} <= set(problem)
    assert problem["status"] == status and problem["instance"] == "/v1/jobs"
    if pointer is not None:
        assert pointer in [e["pointer"] for e in problem["errors"]], problem
        assert all(e["detail"] for e in problem["errors"])
    assert row_counts() == before


def test_body_over_the_limit_is_413_without_reading_it_into_a_job(api_client, auth, row_counts, settings_pg):
    before = row_counts()
    big = b'{"pad": "' + b"x" * settings_pg.max_body_bytes + b'"}'
    r = api_client.post("/v1/jobs", content=big, headers={**auth, "Content-Type": "application/json"})
    assert r.status_code == 413 and r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["limit_bytes"] == settings_pg.max_body_bytes
    assert row_counts() == before


def test_chunked_body_over_the_limit_is_413_too(api_client, auth, settings_pg):
    def chunks():  # no Content-Length: the middleware must count the streamed bytes
        for _ in range(settings_pg.max_body_bytes // 65536 + 2):
            yield b" " * 65536
    r = api_client.post("/v1/jobs", content=chunks(), headers={**auth, "Content-Type": "application/json"})
    assert r.status_code == 413


def test_messages_speak_naval_architecture(api_client, auth, make_case):
    r = api_client.post("/v1/jobs", json=_case(make_case, _set(["hull", "draft"], -1.0)), headers=auth)
    assert r.json()["errors"][0]["detail"] == "draft must be greater than 0.0 m (got -1.0)"
    r = api_client.post("/v1/jobs", json=_case(make_case, _set(["analysis", "kind"], "cfd")), headers=auth)
    detail = r.json()["errors"][0]["detail"]
    for kind in ("frequency_domain", "time_domain", "flare_study", "lookup_table"):
        assert kind in detail


def test_hull_registration_problems_use_the_same_pointers(api_client, auth, make_hull, row_counts):
    before = row_counts()
    hull = make_hull()
    hull["stations"][0]["offsets"][1] = [-1.0, 0.0]
    r = api_client.post("/v1/hulls", json={"hull": hull, "mass": {"vcg": 1.0}}, headers=auth)
    assert r.status_code == 422 and r.json()["errors"][0]["pointer"] == "/hull/stations/0/offsets/1"
    assert "half-breadth" in r.json()["errors"][0]["detail"]
    assert row_counts() == before


def test_unknown_route_and_method_are_problems_too(api_client, auth):
    r = api_client.get("/v1/nothing", headers=auth)
    assert r.status_code == 404 and r.headers["content-type"].startswith("application/problem+json")
    r = api_client.delete("/v1/jobs", headers=auth)
    assert r.status_code == 405 and r.json()["status"] == 405


def test_case_level_messages_say_what_is_missing_not_that_the_body_is_no_object(api_client, auth, make_case):
    # the model-level checks of the case (hull, mass, conditions) used to come out as
    # "the request body must be a JSON object"
    case = make_case()
    del case["conditions"]
    r = api_client.post("/v1/jobs", json=case, headers=auth)
    assert r.json()["errors"] == [{"pointer": "/conditions", "detail": "a frequency_domain analysis needs "
                                   "conditions (speeds, headings_deg, omegas or wavelength_ratios)"}]
    r = api_client.post("/v1/jobs", json={k: v for k, v in make_case().items() if k != "mass"}, headers=auth)
    assert r.json()["errors"][0]["pointer"] == "/mass" and "vcg" in r.json()["errors"][0]["detail"]


def test_unicode_names_are_stored_and_returned_unchanged(api_client, auth, make_hull):
    name = "Wigley \u2162 \u2013 \u8239\u4f53 \U0001f6a2"
    r = api_client.post("/v1/hulls", json={"hull": make_hull(name=name), "mass": {"vcg": 1.0}}, headers=auth)
    assert r.status_code == 201, r.text
    assert api_client.get(f"/v1/hulls/{r.json()['id']}", headers=auth).json()["name"] == name


def test_idempotency_key_of_10_kb_is_refused_before_anything_is_stored(api_client, auth, make_case, row_counts):
    before = row_counts()
    r = api_client.post("/v1/jobs", json=make_case(), headers={**auth, "Idempotency-Key": "k" * 10_240})
    assert r.status_code == 400 and r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["errors"][0]["parameter"] == "Idempotency-Key"
    assert row_counts() == before


def _cursor(created_at: str, row_id: str) -> str:
    return base64.urlsafe_b64encode(json.dumps([created_at, row_id]).encode()).decode().rstrip("=")


@pytest.mark.parametrize("query, parameter", [
    ("limit=0", "limit"), ("limit=10000", "limit"), ("limit=ten", "limit"),
    ("cursor=forged", "cursor"),  # base64url characters, but not a cursor this API issued
    ("cursor=WyJ4IiwgInkiXQ", "cursor"),  # base64url of ["x", "y"]: no timestamp
    ("cursor=%00%01", "cursor"), ("cursor=" + "A" * 1000, "cursor"),
    # forged: offsets at the ends of the calendar have no UTC time (an OverflowError, a 500 before),
    # and an id that is no id (NUL: PostgreSQL refuses it in a parameter)
    ("cursor=" + _cursor("0001-01-01T00:00:00+14:00", "x"), "cursor"),
    ("cursor=" + _cursor("9999-12-31T23:59:59-14:00", "x"), "cursor"),
    ("cursor=" + _cursor("2020-01-01T00:00:00+00:00", "a\u0000b"), "cursor")])
@pytest.mark.parametrize("collection", ["/v1/jobs", "/v1/hulls"])
def test_bad_page_parameters_name_the_parameter(api_client, auth, collection, query, parameter):
    r = api_client.get(f"{collection}?{query}", headers=auth)
    assert r.status_code in (400, 422) and r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["errors"][0]["parameter"] == parameter


def test_a_revoked_key_is_401_and_an_admin_cannot_revoke_its_own_key(api_client, admin_key, make_key, make_case,
                                                                      row_counts):
    admin = {"Authorization": f"Bearer {admin_key}"}
    victim = make_key()
    prefix = victim.split("_")[1]
    assert api_client.post(f"/v1/admin/keys/{prefix}/revoke", headers=admin).status_code == 200
    before = row_counts()
    r = api_client.post("/v1/jobs", json=make_case(), headers={"Authorization": f"Bearer {victim}"})
    assert r.status_code == 401 and r.headers["content-type"].startswith("application/problem+json")
    assert "revoked" in r.json()["detail"] and row_counts() == before
    r = api_client.post(f"/v1/admin/keys/{admin_key.split('_')[1]}/revoke", headers=admin)
    assert r.status_code == 409 and r.json()["type"].endswith("revoke-own-key")
    assert api_client.get("/v1/admin/keys", headers=admin).status_code == 200  # still usable


def test_405_lists_every_method_of_the_resource(api_client, auth):
    # Starlette named only the first route's method (POST for /v1/jobs, which has GET too)
    for path, allowed in (("/v1/jobs", "GET, POST"), ("/v1/hulls", "GET, POST"), ("/v1/jobs/abc", "GET")):
        r = api_client.request("PUT", path, headers=auth)
        assert r.status_code == 405 and r.headers["allow"] == allowed


@pytest.mark.parametrize("method, path", [
    ("GET", "/v1/jobs/a%00b"), ("GET", "/v1/jobs/a%00b/result"), ("POST", "/v1/jobs/a%00b/cancel"),
    ("GET", "/v1/hulls/a%00b"), ("GET", "/v1/jobs/" + "x" * 5000)])
def test_ids_that_cannot_be_ids_are_422_naming_the_parameter(api_client, auth, method, path):
    # a NUL byte reached PostgreSQL and came back as a 500 ("cannot contain NUL characters")
    r = api_client.request(method, path, headers=auth)
    assert r.status_code == 422 and r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["errors"][0]["parameter"] in ("job_id", "hull_id")


@pytest.mark.parametrize("path", ["/v1/admin/keys/a%00b/revoke", "/v1/admin/jobs/a%00b/retry"])
def test_admin_ids_with_nul_are_422_too(api_client, admin_key, path):
    r = api_client.post(path, headers={"Authorization": f"Bearer {admin_key}"})
    assert r.status_code == 422 and r.json()["errors"][0]["parameter"] in ("prefix", "job_id")


def test_hull_id_with_nul_in_the_body_is_422_before_any_lookup(api_client, auth, make_case, row_counts):
    before = row_counts()
    body = {**{k: v for k, v in make_case().items() if k not in ("hull", "mass")}, "hull_id": "a\u0000b"}
    r = api_client.post("/v1/jobs", json=body, headers=auth)
    assert r.status_code == 422 and r.json()["errors"][0]["pointer"] == "/hull_id"
    assert row_counts() == before


def test_zero_breadth_hull_registration_is_422_not_500(api_client, auth, make_hull, row_counts):
    # solver.hydrostatics raised a plain ValueError ("no immersed volume"): a 500 before
    before = row_counts()
    hull = make_hull()
    _zero_breadth({"hull": hull})
    r = api_client.post("/v1/hulls", json={"hull": hull, "mass": {"vcg": 1.0}}, headers=auth)
    assert r.status_code == 422 and r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["errors"][0]["pointer"] == "/hull/stations"
    assert "waterline breadth" in r.json()["errors"][0]["detail"]
    assert row_counts() == before


def test_same_idempotency_key_with_another_body_names_the_header(api_client, auth, make_case, row_counts):
    headers = {**auth, "Idempotency-Key": "one-request"}
    assert api_client.post("/v1/jobs", json=make_case(), headers=headers).status_code == 202
    before = row_counts()
    r = api_client.post("/v1/jobs", json=make_case(omegas=[0.7]), headers=headers)
    assert r.status_code == 422 and r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["errors"] == [{"parameter": "Idempotency-Key", "in": "header",
                                   "detail": "already used with a different request body"}]
    assert row_counts() == before


def test_idempotency_key_with_a_control_character_is_400(api_client, auth, make_case, row_counts):
    before = row_counts()
    r = api_client.post("/v1/jobs", json=make_case(), headers={**auth, "Idempotency-Key": "tour\x01"})
    assert r.status_code == 400 and r.json()["errors"][0]["parameter"] == "Idempotency-Key"
    assert row_counts() == before


@pytest.mark.parametrize("path", ["/v1/jobs", "/v1/hulls", "/v1/admin/keys"])
@pytest.mark.parametrize("content_type", ["text/plain", "application/x-www-form-urlencoded", None])
def test_a_body_that_is_not_json_is_415_and_writes_nothing(api_client, admin_key, make_case, row_counts,
                                                           path, content_type):
    before = row_counts()
    headers = {"Authorization": f"Bearer {admin_key}"} | ({"Content-Type": content_type} if content_type else {})
    r = api_client.post(path, content=json.dumps(make_case()).encode(), headers=headers)
    assert r.status_code == 415 and r.headers["content-type"].startswith("application/problem+json"), r.text
    assert r.json()["type"].endswith("unsupported-media-type") and r.json()["title"] == "Unsupported Media Type"
    assert "application/json" in r.json()["detail"] and r.headers["Accept-Post"] == "application/json"
    assert row_counts() == before


def test_json_media_types_with_parameters_or_suffixes_are_json(api_client, auth, make_case):
    for content_type in ("application/json; charset=utf-8", "application/merge-patch+json"):
        r = api_client.post("/v1/jobs", content=json.dumps({**make_case(), "force": True}).encode(),
                            headers={**auth, "Content-Type": content_type})
        assert r.status_code == 202, (content_type, r.text)


def test_titles_say_whether_a_case_or_a_request_was_invalid(api_client, admin_key, auth, make_case, make_hull):
    r = api_client.post("/v1/jobs", json={**make_case(), "extra": 1}, headers=auth)
    assert (r.status_code, r.json()["title"]) == (422, "Invalid case")
    r = api_client.post("/v1/hulls", json={"hull": make_hull(draft=-1.0), "mass": {"vcg": 1.0}}, headers=auth)
    assert (r.status_code, r.json()["title"]) == (422, "Invalid case")
    for r in (api_client.get("/v1/jobs?limit=0", headers=auth), api_client.get("/v1/hulls?limit=x", headers=auth),
              api_client.get("/v1/jobs/a%00b", headers=auth),
              api_client.post("/v1/admin/keys", json={"owner": "", "scopes": ["jobs:read"]},
                              headers={"Authorization": f"Bearer {admin_key}"})):
        assert (r.status_code, r.json()["title"]) == (422, "Invalid request"), r.text


def test_unknown_fields_are_told_the_names_of_their_own_body(api_client, admin_key, auth, make_hull, row_counts):
    # review finding: both listed the case's fields (hull_id, ..., force)
    before = row_counts()
    r = api_client.post("/v1/hulls", json={"hull": make_hull(), "mass": {"vcg": 1.0}, "conditions": {}}, headers=auth)
    assert r.json()["errors"] == [{"pointer": "/conditions",
                                   "detail": "unknown field 'conditions'; allowed here: hull, mass, environment"}]
    r = api_client.post("/v1/admin/keys", json={"owner": "c", "scopes": ["jobs:read"], "scope": "x"},
                        headers={"Authorization": f"Bearer {admin_key}"})
    assert r.json()["errors"] == [{"pointer": "/scope", "detail": "unknown field 'scope'; allowed here: owner, scopes, name"}]
    assert row_counts() == before


def test_a_registered_hull_goes_through_the_same_solver_checks(api_client, auth, make_case, make_hull, row_counts):
    hull_id = api_client.post("/v1/hulls", json={"hull": make_hull(), "mass": {"vcg": 1.0}}, headers=auth).json()["id"]
    before = row_counts()
    base = {"hull_id": hull_id, "conditions": make_case()["conditions"]}
    r = api_client.post("/v1/jobs", json={**base, "environment": {"depth": 5.0}}, headers=auth)
    assert r.status_code == 422 and r.json()["errors"][0]["pointer"] == "/environment/depth", r.text
    conditions = {"speeds": [0.0], "headings_deg": [180], "wavelength_ratios": [1e-7]}  # 1 mm on the 10 m barge
    r = api_client.post("/v1/jobs", json={**base, "conditions": conditions}, headers=auth)
    assert r.status_code == 422 and r.json()["errors"][0]["pointer"] == "/conditions/wavelength_ratios/0", r.text
    assert row_counts() == before
    assert api_client.post("/v1/jobs", json=base, headers=auth).status_code == 202
