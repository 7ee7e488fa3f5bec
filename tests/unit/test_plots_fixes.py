"""Plot fixes found when tried as a new user (issue 12): a response zero by symmetry is drawn
as zero (not 1e-15 deg/m of round-off) and a plot of nothing else is not offered; the sea-state
legend does not cover the bars; a plot is rendered once per job (api.plots.cache)."""
from __future__ import annotations

import copy

import matplotlib
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from api.plots import catalog, series
from api.plots.render import _RC, draw_rao, draw_sea_state
from tests.unit.test_plots import svg_text, wigley_case


@pytest.fixture(scope="module")
def frequency_domain_document():
    from worker.pipeline import run_case

    case = wigley_case()  # 2 speeds x headings 180, 150 x 6 frequencies, one sea state
    return run_case(case), case


def _head_seas_only(document: dict) -> dict:
    """The document cut to its 180 deg heading (index 0): roll, sway and yaw are round-off there."""
    doc = copy.deepcopy(document)
    raos = doc["raos"]
    raos["heading_deg"] = np.asarray(raos["heading_deg"])[:1]
    for name, value in list(raos.items()):
        if isinstance(value, dict):
            for part in ("amplitude", "phase_deg"):
                if value.get(part) is not None:
                    value[part] = np.asarray(value[part])[:, :1]
        elif name not in ("speed", "heading_deg", "omega", "wavelength_ratio") and value is not None \
                and np.ndim(value) == 3:
            raos[name] = np.asarray(value)[:, :1]
    doc.pop("added_resistance", None)
    return doc


def test_roll_in_head_seas_is_round_off_below_the_noise_floor(frequency_domain_document):
    document, case = frequency_domain_document
    roll = np.abs(np.asarray(document["raos"]["roll"]["amplitude"], dtype=float))
    k_max = float(np.max(series.wave_number(document, case)))
    assert roll[:, 0].max() < series.NOISE_FRACTION * k_max  # head seas: zero by symmetry (measured ~1e-17)
    assert roll[:, 1].max() > 1e3 * series.NOISE_FRACTION * k_max  # 150 deg: a real response
    assert series.silent_headings(document, case, "roll").tolist() == [True, False]
    assert series.silent_headings(document, case, "heave").tolist() == [False, False]


def test_the_head_sea_roll_panel_is_drawn_as_zero_and_says_so(frequency_domain_document):
    document, case = frequency_domain_document
    with matplotlib.rc_context(_RC):
        fig = Figure()
        FigureCanvasAgg(fig)
        draw_rao(fig, document, case, "roll")
        head = fig.axes[0]
        assert all(np.all(np.asarray(line.get_ydata()) == 0.0) for line in head.get_lines())
        assert head.get_ylim() == (0.0, 1.0)  # not an autoscaled axis of 1e-15 deg/m
        assert "zero by symmetry" in [t.get_text() for t in head.texts]
        assert max(np.max(line.get_ydata()) for line in fig.axes[1].get_lines()) > 0.1  # deg/m at 150 deg


def test_a_plot_that_would_only_show_round_off_is_not_offered(frequency_domain_document):
    document, case = frequency_domain_document
    names = catalog.names(_head_seas_only(document), case)
    assert "rao-heave" in names and "rao-pitch" in names
    assert not {"rao-roll", "rao-sway", "rao-yaw"} & set(names)
    assert "rao-roll" in catalog.names(document, case)  # with 150 deg it has something to show


def test_the_sea_state_legend_covers_no_bar(frequency_domain_document):
    document, case = frequency_domain_document
    with matplotlib.rc_context(_RC):
        fig = Figure()
        canvas = FigureCanvasAgg(fig)
        draw_sea_state(fig, document, case, 0)
        canvas.draw()
        renderer = canvas.get_renderer()
        legends = fig.legends + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
        assert legends, "the sea-state plot names its speeds"
        bars = [p.get_window_extent(renderer) for ax in fig.axes for p in ax.patches if p.get_height() > 0]
        assert bars
        for legend in legends:
            box = legend.get_window_extent(renderer)
            assert not any(box.overlaps(bar) for bar in bars)
            for ax in fig.axes:  # outside every panel: no future bar can hide under it either
                assert not box.overlaps(ax.get_window_extent(renderer))


def test_rendered_roll_svg_carries_the_zero_note(frequency_domain_document):
    from api.plots.render import render_plot

    document, case = frequency_domain_document
    assert "zero by symmetry" in svg_text(render_plot("rao-roll", document, case))


def test_a_plot_is_rendered_once_then_served_from_the_cache(tmp_path, frequency_domain_document, monkeypatch):
    from api.db.migrate import upgrade
    from api.db.models import Job, PlotCache, new_id
    from api.db.session import session_scope
    from api.plots import cache
    from api.settings import Settings

    document, case = frequency_domain_document
    settings = Settings(home=tmp_path, embedded_worker=False)
    upgrade(settings.database_url)
    calls = []
    real = cache.render
    monkeypatch.setattr(cache, "render", lambda *a: calls.append(a[0].name) or real(*a))
    ref = catalog.find("rao-heave", document, case)
    with session_scope(settings) as session:
        job = Job(id=new_id(), owner="o", kind="frequency_domain", status="succeeded", spec=case, spec_hash="h")
        session.add(job)
        session.flush()
        first = cache.svg(session, job, ref, document)
        second = cache.svg(session, job, ref, document)
        row = session.get(PlotCache, (job.id, "rao-heave", cache.version()))
    assert first == second and calls == ["rao-heave"]
    assert row is not None and len(row.svg_zlib) < len(first) / 3  # stored compressed
