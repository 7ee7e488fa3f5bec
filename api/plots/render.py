"""Result document -> SVG bytes, one drawing function per plot family of :mod:`api.plots.catalog`.

matplotlib's object API (``matplotlib.figure.Figure`` on an Agg canvas, never pyplot, whose
global figure manager is not safe in a threaded server). The rcParams that make the SVG
reproducible (``svg.hashsalt``: stable clip-path ids; no ``Date`` metadata) and text kept as
``<text>`` (``svg.fonttype = none``: small files, searchable labels) are applied around each
render under one lock, as ``rc_context`` changes process-wide state.

Conventions on every axis (DESIGN.md section 2): beta = 180 deg head seas, 0 following seas;
amplitudes per unit wave amplitude; rotations in deg/m (the wire carries rad/m).
"""
from __future__ import annotations

import gc
import io
import math
import threading
from contextlib import contextmanager
from typing import Any, Callable, Iterator, Mapping

import matplotlib
import numpy as np
# The Agg canvas is attached to each figure explicitly: no global matplotlib.use(), no pyplot.
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from api.plots import series
from api.plots.catalog import PlotRef, find, heading_label

__all__ = ["MAX_PANELS", "render", "render_plot", "draw_rao", "draw_rao_pitch_nondimensional",
           "draw_added_resistance", "draw_relative_motion", "draw_time_domain", "draw_flare_study",
           "draw_sea_state", "to_svg"]

MAX_PANELS = 6
ROTATIONS = series.ROTATIONS
CONVENTION = "β: 180° = head seas, 0° = following seas, 90° = waves travelling to port"
# axes.titley fixed: the automatic title placement measures every tick label again (a fifth of
# the render time); the titles sit above axes without top tick labels anyway.
_RC = {"svg.hashsalt": "seakeep", "svg.fonttype": "none", "font.size": 9.0, "axes.grid": True,
       "grid.alpha": 0.35, "legend.fontsize": 7.5, "legend.framealpha": 0.85, "axes.titley": 1.0}
_LOCK = threading.Lock()

Doc = Mapping[str, Any]
Spec = Mapping[str, Any] | None


# ------------------------------------------------------------------ shared pieces
def to_svg(fig: Figure) -> bytes:
    """The figure as SVG bytes, without a creation date (identical input -> identical bytes)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="svg", metadata={"Date": None})
    return buffer.getvalue()


def _heading_text(h: float) -> str:
    b = float(h) % 360.0
    name = {180.0: "head seas", 0.0: "following seas", 90.0: "beam seas, towards port",
            270.0: "beam seas, towards starboard"}.get(b)
    if name is None:
        name = "bow quartering" if math.cos(math.radians(b)) < 0 else "stern quartering"
    return f"β = {heading_label(h)}° ({name})"


def _speed_text(u: float, document: Doc, spec: Spec) -> str:
    length = series.lpp(document, spec)
    text = f"U = {u:.3g} m/s"
    if length:
        text += f", Fn = {u / math.sqrt(series.gravity(document, spec) * length):.3f}"
    return text


def _grid(fig: Figure, rows: int, cols: int, *, w: float = 4.0, h: float = 2.8, top: float = 0.85,
          gap: float = 0.85, sharex: bool = False, bottom: float = 0.55) -> np.ndarray:
    """A rows x cols grid of axes with fixed margins in inches (a layout engine would lay the
    figure out twice and double the render time); the figure is sized to fit."""
    left, right, wgap = 0.9, 0.2, 0.9
    width = left + cols * w + (cols - 1) * wgap + right
    height = top + rows * h + (rows - 1) * gap + bottom
    fig.set_size_inches(width, height)
    axes = fig.subplots(rows, cols, squeeze=False, sharex=sharex, gridspec_kw={
        "left": left / width, "right": 1.0 - right / width, "bottom": bottom / height,
        "top": 1.0 - top / height, "wspace": wgap / w, "hspace": gap / h})
    for ax in axes.ravel():  # a handful of ticks: each one costs a text layout per render
        ax.xaxis.set_major_locator(MaxNLocator(6))
        ax.yaxis.set_major_locator(MaxNLocator(5))
    return axes


def _title(fig: Figure, text: str) -> None:
    fig.suptitle(text, fontsize=10, y=1.0 - 0.08 / fig.get_size_inches()[1], va="top")


def _panels(fig: Figure, n: int, max_panels: int = MAX_PANELS) -> list[Any]:
    """Up to ``max_panels`` axes on a grid of at most 3 columns. A note at the foot of the
    figure says when panels were left out."""
    shown = min(n, max_panels)
    cols = 2 if shown == 4 else min(shown, 3)  # 2 x 2 for four: no hidden axes (each costs ~20 ms)
    rows = math.ceil(shown / cols)
    axes = list(_grid(fig, rows, cols).ravel())
    for ax in axes[shown:]:
        ax.set_visible(False)
    if n > shown:
        fig.text(0.01, 0.01, f"showing the first {shown} of {n} headings", fontsize=7.5, style="italic")
    return axes[:shown]


def _marker(x: np.ndarray) -> str:
    """Dots on the computed frequencies while they are few enough to tell apart (and cheap to draw)."""
    return "o" if x.size <= 16 else ""


def _x_axis(document: Doc, spec: Spec) -> tuple[np.ndarray, str]:
    ratio = series.wavelength_ratio(document, spec)
    if ratio is not None:
        return ratio, "wavelength ratio λ/L (-)"
    return series.floats(document["raos"]["omega"]), "wave frequency ω (rad/s)"


def _per_speed_panels(fig: Figure, document: Doc, spec: Spec, values: np.ndarray, ylabel: str,
                      title: str, silent: np.ndarray | None = None) -> None:
    """``values`` [s][h][w] vs the wave axis: a line per speed, a panel per heading; the headings
    ``silent`` flags (zero up to round-off) are drawn as zero and say so."""
    raos = document["raos"]
    x, xlabel = _x_axis(document, spec)
    order = np.argsort(x)
    speeds, headings = series.floats(raos["speed"]), series.floats(raos["heading_deg"])
    axes = _panels(fig, len(headings))
    for j, ax in enumerate(axes):
        for i, u in enumerate(speeds):
            ax.plot(x[order], values[i, j, order], marker=_marker(x), markersize=2.5, lw=1.4,
                    label=_speed_text(u, document, spec))
        ax.set_title(_heading_text(headings[j]), fontsize=9)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_ylim(bottom=0.0)
        if silent is not None and silent[j]:
            ax.set_ylim(0.0, 1.0)  # not an autoscaled axis of round-off
            ax.text(0.5, 0.55, "zero by symmetry", transform=ax.transAxes, ha="center", style="italic")
    axes[0].legend(loc="upper right")  # the same speeds in every panel: one legend
    _title(fig, f"{title}\n{CONVENTION}")


# ------------------------------------------------------------------ frequency domain
def draw_rao(fig: Figure, document: Doc, spec: Spec, dof: str) -> None:
    """|RAO| of ``dof`` (m/m; rotations in deg/m) vs lambda/L: a line per speed, a panel per heading."""
    amplitude = series.floats(document["raos"][dof]["amplitude"])
    silent = series.silent_headings(document, spec, dof)
    amplitude[:, silent, :] = 0.0  # round-off of a zero (1e-17 rad/m) drawn as the zero it is
    if dof in ROTATIONS:
        values, unit = np.degrees(amplitude), "deg/m"
    else:
        values, unit = amplitude, "m/m"
    _per_speed_panels(fig, document, spec, values, f"{dof} amplitude / ζa ({unit})",
                      f"{dof} RAO about the CG (amplitude per unit wave amplitude)", silent)


def draw_rao_pitch_nondimensional(fig: Figure, document: Doc, spec: Spec, key: None = None) -> None:
    """Pitch per wave slope, eta5 / (k zeta_a) (-), PNA Vol. III's nondimensional pitch."""
    raos = document["raos"]
    if raos.get("pitch_over_k_zeta") is not None:
        values = series.floats(raos["pitch_over_k_zeta"])
    else:
        values = series.floats(raos["pitch"]["amplitude"]) / series.wave_number(document, spec)
    _per_speed_panels(fig, document, spec, values, "pitch amplitude / (k ζa) (-)",
                      "pitch RAO per wave slope k ζa")


def draw_added_resistance(fig: Figure, document: Doc, spec: Spec, heading_index: int) -> None:
    """sigma_aw vs lambda/L at one heading: a line per method (recommended bold), a panel per speed.
    Points where a method is not defined (its ``valid`` mask) are left out."""
    raos, ar = document["raos"], document["added_resistance"]
    x, xlabel = _x_axis(document, spec)
    order = np.argsort(x)
    speeds = series.floats(raos["speed"])
    recommended = ar.get("recommended")
    axes = _panels(fig, len(speeds), max_panels=len(speeds))
    for i, ax in enumerate(axes):
        for method, entry in ar["methods"].items():
            sigma = series.floats(entry["sigma_aw"])[i, heading_index]
            if entry.get("valid") is not None:
                sigma = np.where(np.asarray(entry["valid"], dtype=bool)[i, heading_index], sigma, np.nan)
            bold = method == recommended
            ax.plot(x[order], sigma[order], lw=2.8 if bold else 1.2, marker=_marker(x), markersize=2.0,
                    color="black" if bold else None, zorder=3 if bold else 2,
                    label=f"{method} (recommended)" if bold else method)
        ax.set_title(_speed_text(speeds[i], document, spec), fontsize=9)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("σaw = Raw / (ρ g ζa² B²/L) (-)")
        ax.axhline(0.0, color="grey", lw=0.6)
    axes[0].legend(loc="upper right")  # the same methods in every panel: one legend
    heading = series.floats(raos["heading_deg"])[heading_index]
    _title(fig, f"added resistance in regular waves, {_heading_text(heading)}; σaw > 0 opposes the "
                f"forward speed\n{CONVENTION}")


def draw_relative_motion(fig: Figure, document: Doc, spec: Spec, point: Any) -> None:
    """|r| = |C_sw (s3 - zeta)| (m/m) at ``point`` vs lambda/L per speed (PNA Vol. III Fig. 84)."""
    values = np.abs(series.relative_motion(document, spec, point))
    swell = "" if point.swell_up == 1.0 else f", swell-up factor {point.swell_up:g}"
    _per_speed_panels(fig, document, spec, values, "relative motion |s3 - ζ| / ζa (m/m)",
                      f"vertical relative motion at '{point.name}' (x = {point.x:g} m from the AP, "
                      f"y = {point.y:g} m{swell})")


def draw_sea_state(fig: Figure, document: Doc, spec: Spec, index: int) -> None:
    """Significant amplitudes of the motions per speed: translations (m) and rotations (deg)."""
    state = document["sea_states"][index]
    speeds = series.floats(state["speed"])
    motions = state["motions"]
    groups = [("translations", "significant amplitude (m)", [d for d in ("surge", "sway", "heave") if d in motions]),
              ("rotations", "significant amplitude (deg)", [d for d in ("roll", "pitch", "yaw") if d in motions])]
    groups = [g for g in groups if g[2]]
    # the legend goes under the panels, outside every axes: inside it covered the tallest bars
    ncol = min(len(speeds), 3)
    legend_rows = math.ceil(len(speeds) / max(ncol, 1))
    axes = _grid(fig, 1, len(groups), w=3.8, h=2.8, bottom=0.75 + 0.2 * legend_rows)[0]
    width = 0.8 / max(len(speeds), 1)
    for ax, (label, ylabel, dofs) in zip(axes, groups):
        for i, u in enumerate(speeds):
            heights = series.floats([motions[d]["significant"][i] for d in dofs])
            if label == "rotations":  # rad on the wire
                heights = np.degrees(heights)
            ax.bar(np.arange(len(dofs)) + (i - (len(speeds) - 1) / 2) * width, heights, width,
                   label=_speed_text(u, document, spec))
        ax.set_xticks(np.arange(len(dofs)), dofs)
        ax.set_ylabel(ylabel)
        ax.set_title(label, fontsize=9)
    handles, labels = axes[0].get_legend_handles_labels()  # the same speeds in every panel
    fig.legend(handles, labels, loc="lower center", ncol=ncol, bbox_to_anchor=(0.5, 0.0), frameon=False)
    spectrum = state.get("spec") or {}
    heading = state.get("heading_deg", spectrum.get("heading_deg"))
    parts = [f"sea state '{state.get('name', index)}'"]
    if spectrum.get("hs") is not None:
        parts.append(f"Hs = {spectrum['hs']:g} m")
    if spectrum.get("tp") is not None:
        parts.append(f"Tp = {spectrum['tp']:g} s")
    if spectrum.get("spectrum"):
        parts.append(str(spectrum["spectrum"]))
    title = ", ".join(parts)
    if heading is not None:
        title += f"\nmean {_heading_text(heading)}; significant = 2 sqrt(m0)"
    _title(fig, title)


# ------------------------------------------------------------------ time domain, flare study
def draw_time_domain(fig: Figure, document: Doc, spec: Spec, key: None = None) -> None:
    """Heave (m), pitch (deg, bow down) and F_A(t) (N) histories on three stacked axes."""
    td = document["time_domain"]
    t = series.floats(td["t"])
    axes = _grid(fig, 3, 1, w=7.0, h=1.8, top=0.6, gap=0.25, sharex=True)[:, 0]
    rows = [(series.floats(td["heave"]), "heave at G (m, up)"),
            (np.degrees(series.floats(td["pitch"])), "pitch (deg, bow down)"),
            (series.floats(td["added_resistance"]), "F_A(t) (N)")]
    for ax, (y, label) in zip(axes, rows):
        ax.plot(t, y, lw=1.0)
        ax.set_ylabel(label)
        if td.get("analysis_start") is not None:
            ax.axvline(float(td["analysis_start"]), color="grey", ls="--", lw=0.8)
    if td.get("quasi_mean_added_resistance") is not None:
        mean = float(td["quasi_mean_added_resistance"])
        axes[2].axhline(mean, color="black", lw=1.4, label=f"quasi-mean {mean:.4g} N")
        axes[2].legend(loc="upper right")
    axes[2].set_xlabel("time t (s); dashed: start of the analysed periods")
    options = ((spec or {}).get("analysis") or {}).get("options") or {}
    parts = ["time-domain histories"]
    if td.get("amplitude") is not None:
        parts.append(f"ζa = {float(td['amplitude']):g} m")
    if options.get("omega") is not None:
        parts.append(f"ω = {float(options['omega']):g} rad/s")
    if options.get("speed") is not None:
        parts.append(f"U = {float(options['speed']):.3g} m/s")
    if td.get("omega_e") is not None:
        parts.append(f"ωe = {float(td['omega_e']):.4g} rad/s")
    if options.get("heading_deg") is not None or options:
        parts.append(_heading_text(float(options.get("heading_deg", 180.0))))
    _title(fig, ", ".join(parts))


def draw_flare_study(fig: Figure, document: Doc, spec: Spec, key: None = None) -> None:
    """Increase of the quasi-mean added resistance (%) over the original hull vs flare change,
    a line per (wave amplitude, wave frequency) (Fang, Lee & Huang 2013, Tables 4-6)."""
    fs = document["flare_study"]
    flare = series.floats(fs["flare_deg"])
    increase = series.floats(fs["increase_pct"])  # [f][a][w]
    length = series.lpp(document, spec)
    g = series.gravity(document, spec)
    order = np.argsort(flare)
    ax = _grid(fig, 1, 1, w=6.0, h=3.6, top=0.5)[0, 0]
    for j, a in enumerate(fs["amplitudes"]):
        for k, w in enumerate(fs["omegas"]):
            label = f"ζa = {a:g} m, ω = {w:g} rad/s"
            if length:
                label += f" (λ/L = {2.0 * math.pi * g / (w**2 * length):.2f})"
            ax.plot(flare[order], increase[order, j, k], marker="o", markersize=3.5, lw=1.3, label=label)
    ax.axhline(0.0, color="grey", lw=0.8)
    ax.set_xlabel("bow-flare change (deg, positive = more flare)")
    ax.set_ylabel("increase of the quasi-mean added resistance (%)")
    ax.legend(loc="upper right")
    speed = (((spec or {}).get("analysis") or {}).get("options") or {}).get("speed")
    suffix = f", U = {float(speed):.3g} m/s" if speed is not None else ""
    _title(fig, f"bow-flare study: 100 (R_flare / R_original - 1){suffix}")


DRAW: dict[str, Callable[..., None]] = {
    "rao": draw_rao,
    "rao-pitch-nondimensional": draw_rao_pitch_nondimensional,
    "added-resistance": draw_added_resistance,
    "relative-motion": draw_relative_motion,
    "sea-state": draw_sea_state,
    "time-domain": draw_time_domain,
    "flare-study": draw_flare_study,
}


def render(ref: PlotRef, document: Doc, spec: Spec = None) -> bytes:
    """SVG bytes of the catalogued plot ``ref`` of ``document`` (case ``spec`` for the points)."""
    with _LOCK, matplotlib.rc_context(_RC), _no_gc():
        fig = Figure()
        FigureCanvasAgg(fig)
        DRAW[ref.family](fig, document, spec, ref.key)
        return to_svg(fig)


@contextmanager
def _no_gc() -> Iterator[None]:
    """The cyclic garbage collector paused for one render. A figure is some thousands of young
    objects that all survive until it is saved, so the collector ran full passes over the
    whole process's heap (the result documents included) for nothing: about a quarter of the
    render's CPU time (benchmarks/plots.py). The figure's cycles are collected afterwards."""
    paused = gc.isenabled()
    if paused:
        gc.disable()
    try:
        yield
    finally:
        if paused:
            gc.enable()


def render_plot(name: str, document: Doc, spec: Spec = None) -> bytes:
    """SVG bytes of the plot called ``name``; LookupError when the document does not support it."""
    ref = find(name, document, spec)
    if ref is None:
        raise LookupError(name)
    return render(ref, document, spec)
