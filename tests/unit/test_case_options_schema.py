"""``analysis.options`` per kind: every option the pipeline reads is checked at submission (a bad
value is a 422 whose pointer names it) and documented in the OpenAPI description."""
from __future__ import annotations

import inspect
import re

import pytest
from pydantic import ValidationError

from api.openapi_export import openapi_document
from api.problems import from_validation_errors
from api.schemas.case import (MAX_TIME_DOMAIN_POINTS, OPTIONS_MODELS, CaseIn, FlareStudyOptions,
                              TimeDomainOptions)
from solver import seastates
from solver.timedomain import simulate
from worker import pipeline

BASE = {"time_domain": {"amplitude": 0.1, "omega": 1.0}, "flare_study": {"amplitudes": [0.1], "omegas": [1.0]},
        "frequency_domain": {}}
#: the string options of solver.timedomain.simulate and their choices, the default first
SIMULATE_CHOICES = {"coefficients": ("table", "direct"), "relative_elevation": ("full", "incident"),
                    "hydrodynamics": ("instantaneous", "calm"),
                    "added_resistance": ("radiated_energy", "pressure", "salvesen"), "motions": ("coupled", "linear")}


def _case(kind: str, **options) -> dict:
    stations = [{"x": x, "offsets": [[0, 0], [1, 0], [1, 2]]} for x in (0.0, 5.0, 10.0)]
    return {"hull": {"lpp": 10.0, "draft": 1.0, "stations": stations}, "mass": {"vcg": 1.0},
            "conditions": {"omegas": [1.0]}, "analysis": {"kind": kind, "options": {**BASE[kind], **options}}}


def _pointers(doc: dict) -> list[str]:
    with pytest.raises(ValidationError) as info:
        CaseIn.model_validate(doc)
    problem = from_validation_errors(info.value.errors()).document("/v1/jobs")
    assert problem["status"] == 422
    return [e["pointer"] for e in problem["errors"]]


BAD = [
    ({"coefficients": "panel"}, "coefficients"),
    ({"coefficients": 1}, "coefficients"),
    ({"relative_elevation": "radiated"}, "relative_elevation"),
    ({"hydrodynamics": "frozen"}, "hydrodynamics"),
    ({"added_resistance": "boese"}, "added_resistance"),
    ({"motions": "frozen"}, "motions"),
    ({"table_range": 0.0}, "table_range"),
    ({"table_range": -1.0}, "table_range"),
    ({"table_range": "6"}, "table_range"),
    ({"table_range": True}, "table_range"),
    ({"table_range": 1.0e4}, "table_range"),
]
BAD_POINTS = [
    ({"points": "bow"}, "points"),
    ({"points": 3.0}, "points"),
    ({"points": [1.0, "a"]}, "points/1"),
    ({"points": [1.0e5]}, "points/0"),
    ({"points": {"bow": "x"}}, "points/bow"),
    ({"points": {"bow\n": 9.0}}, "points"),
    ({"points": [1.0] * (MAX_TIME_DOMAIN_POINTS + 1)}, "points"),
]


@pytest.mark.parametrize("kind", ["time_domain", "flare_study"])
@pytest.mark.parametrize("options, pointer", BAD, ids=[f"{p}={o[p]!r}" for o, p in BAD])
def test_a_bad_simulate_option_is_a_422_at_its_name(kind, options, pointer):
    assert _pointers(_case(kind, **options)) == [f"/analysis/options/{pointer}"]


@pytest.mark.parametrize("options, pointer", BAD_POINTS, ids=[f"{p}-{i}" for i, (o, p) in enumerate(BAD_POINTS)])
def test_bad_time_domain_points_are_a_422_at_the_point(options, pointer):
    assert _pointers(_case("time_domain", **options)) == [f"/analysis/options/{pointer}"]


def test_only_the_model_of_the_kind_is_applied():
    # a time-domain case missing its amplitude is one error there, not one per options model
    assert _pointers(_case("time_domain", amplitude=None)) == ["/analysis/options/amplitude"]
    # the flare study does not read points: there the name passes through like any unknown one
    CaseIn.model_validate(_case("flare_study", points="anything"))


@pytest.mark.parametrize("kind", ["time_domain", "flare_study"])
def test_a_case_with_every_new_option_is_valid_and_kept_as_given(kind):
    options = {name: choices[-1] for name, choices in SIMULATE_CHOICES.items()} | {"table_range": 3, "some_seam": [1]}
    if kind == "time_domain":
        options["points"] = {"bow": 9.5, "midship": 5}
    case = CaseIn.model_validate(_case(kind, **options))
    assert case.analysis.options == {**BASE[kind], **options}  # stored as given, not as the model dumps it
    # null is the solver's default, as worker.pipeline._typed_options treats it
    nulls = dict.fromkeys([*SIMULATE_CHOICES, "table_range"]) | ({"points": None} if kind == "time_domain" else {})
    CaseIn.model_validate(_case(kind, **nulls))
    CaseIn.model_validate(_case("time_domain", points=[2.0, 9.5]))


def test_the_options_models_default_to_the_solver_defaults():
    signature = inspect.signature(simulate).parameters
    for name in [*SIMULATE_CHOICES, "table_range"]:
        for model in (TimeDomainOptions, FlareStudyOptions):
            assert model.model_fields[name].default == signature[name].default, (model.__name__, name)
    assert TimeDomainOptions.model_fields["points"].default is signature["points"].default is None


def _options_read(*functions) -> set[str]:
    """The names read as ``options.get("name")`` or ``options["name"]`` in these functions' source."""
    source = "".join(inspect.getsource(f) for f in functions)
    return set(re.findall(r"options(?:\.get\(|\[)\"(\w+)\"", source))


def test_every_option_the_pipeline_reads_is_in_the_model_of_its_kind():
    read = {
        "frequency_domain": _options_read(pipeline._frequency_domain, seastates.sea_state_results),
        "time_domain": _options_read(pipeline._time_domain) | set(pipeline.SIMULATE_OPTIONS),
        "flare_study": _options_read(pipeline._flare_study) | set(pipeline.SIMULATE_OPTIONS)
        | set(pipeline.FLARE_OPTIONS),
    }
    assert "transom_terms" in read["frequency_domain"] and "points" in read["time_domain"]  # the scan works
    for kind, names in read.items():
        assert names <= set(OPTIONS_MODELS[kind].model_fields), (kind, names - set(OPTIONS_MODELS[kind].model_fields))


def test_openapi_documents_the_options_of_each_kind():
    schemas = openapi_document()["components"]["schemas"]
    options = schemas["AnalysisIn"]["properties"]["options"]
    assert [ref["$ref"] for ref in options["anyOf"]] == [
        f"#/components/schemas/{model.__name__}" for model in OPTIONS_MODELS.values()]
    for kind, model in OPTIONS_MODELS.items():
        assert f"{kind}: {model.__name__}" in options["description"]
        assert schemas[model.__name__]["additionalProperties"] is True  # unknown names pass through
    for model in ("TimeDomainOptions", "FlareStudyOptions"):
        props = schemas[model]["properties"]
        for name, choices in SIMULATE_CHOICES.items():
            assert props[name]["anyOf"][0]["enum"] == list(choices), (model, name)
            assert props[name]["default"] == choices[0] and props[name]["description"]
        assert props["table_range"]["anyOf"][0]["exclusiveMinimum"] == 0
        assert props["table_range"]["default"] == 6.0
    points = schemas["TimeDomainOptions"]["properties"]["points"]
    assert "(m)" in points["description"] and {s.get("type") for s in points["anyOf"]} == {"array", "object", "null"}
    assert "points" not in schemas["FlareStudyOptions"]["properties"]
    assert "frequency_refinement" in schemas["FrequencyDomainOptions"]["properties"]
