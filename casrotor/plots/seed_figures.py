"""The seed's Figs. 6-10 drawn from lag-damping curves (casrotor.seed.curves.Curve).

Figs. 6-8: one figure per theory, part (a) theta0 = 0 deg and (b) 3 deg, one curve per
structural analysis. Figs. 9 and 10: theta0 = 0 resp. 3 deg, panels (a) flap-lag-torsion
G = 1, (b) G = 0, (c) modified flap-lag-torsion, one curve per theory. An unconverged point is
a gap in the curve with a cross on the axis, never a number. With rotor-level curves (issue 18,
``figures --inflow dynamic``) every branch that has them also draws the rotor's three lag
modes (regressing, collective, progressing) in its colour, thin, with their own markers.
"""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.transforms as mtransforms  # noqa: E402
import numpy as np  # noqa: E402

from casrotor.seed.curves import Curve  # noqa: E402
from casrotor.seed.settings import (  # noqa: E402
    AERO_PANELS, ANALYSES, ANALYSIS_BY_KEY, EXTRA_ANALYSES, EXTRA_THEORIES, THEORIES, THEORY_LABELS, FigureSettings)

THEORY_STYLES = {"linear": ("tab:blue", "-"), "quasisteady": ("tab:orange", "--"),
                 "dynamic-stall": ("tab:green", "-."), "beddoes-leishman": ("tab:red", ":")}
THEORY_FIGURE = {"linear": "fig6", "quasisteady": "fig7", "dynamic-stall": "fig8"}
COLLECTIVE_FIGURE = {0.0: "fig9", 3.0: "fig10"}
FIGURE_NOTE = ("x on the axis: gap (unconverged, or no mode labelled lag-1); open circle: lag-mode "
               "tracking flagged; open triangle: the more damped half of a split lag pair")


def _legend_label(curve: Curve, label: str) -> str:
    notes = [f"{curve.n_failed} gap{'s' if curve.n_failed > 1 else ''}"] if curve.n_failed else []
    flagged = curve.flagged
    if np.any(flagged):
        notes.append(f"{int(flagged.sum())} tracking flag")
    n_split = int(np.sum(np.isfinite(curve.partner))) if curve.partner is not None else 0
    if n_split:
        notes.append(f"{n_split} split pair")
    return label + (f" ({', '.join(notes)})" if notes else "")


# the rotor's lag modes: (line style, marker, legend word)
ROTOR_STYLES = {"lag-1 regressing": ((0, (3, 1)), "s", "regr."), "lag-1 collective": ((0, (1, 1)), "^", "coll."),
                "lag-1 progressing": ((0, (5, 2, 1, 2)), "v", "progr.")}


def _rotor_lines(rotor_curves, key, color, label) -> list:
    """Panel lines of the rotor lag modes of branch ``key`` (none without rotor curves)."""
    return [(c.get(key), color, ROTOR_STYLES[m][0], f"{label}: rotor DI {ROTOR_STYLES[m][2]}", ROTOR_STYLES[m][1])
            for m, c in (rotor_curves or {}).items() if c.get(key) is not None]


def _draw(ax, curve: Curve, color, linestyle, label, marker="o"):
    y = curve.damping
    flagged = curve.flagged
    thin = marker != "o"
    ax.plot(curve.mu, y, color=color, linestyle=linestyle, marker=marker, ms=3.0 if thin else 2.5,
            lw=0.9 if thin else 1.4, mfc="white" if thin else color, label=_legend_label(curve, label))
    if np.any(flagged):  # lag-mode tracking flagged (mode switch, frequency jump): open marker
        ax.plot(curve.mu[flagged], y[flagged], "o", mfc="white", mec=color, ms=6, zorder=4)
    split = np.isfinite(curve.partner) if curve.partner is not None else np.zeros(len(y), bool)
    if np.any(split):  # the more damped half of a split lag pair: open triangle, no line
        ax.plot(curve.mu[split], curve.partner[split], "v", mfc="white", mec=color, ms=6, zorder=4)
    bad = ~np.isfinite(y)
    if np.any(bad):  # unconverged: a gap in the curve and a cross on the axis, never a number
        trans = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
        ax.plot(curve.mu[bad], np.full(int(bad.sum()), 0.02), "x", color=color, ms=5,
                transform=trans, clip_on=False)


def _overlay(ax, measured, theta0_deg, settings, rpm):
    if measured is None:
        return
    from casrotor.seed.testdata import select
    sub = select(measured, theta0_deg=theta0_deg, alpha_s_deg=settings.alpha_s_deg,
                 coupling=settings.coupling, rpm=rpm)
    if len(sub):
        ax.plot(sub.mu, sub.damping_per_s, "o", color="k", ms=4.5, zorder=5,
                label=f"test data ({', '.join(sub.sources())})")


def _panel(ax, lines, title, measured, theta0, settings, rpm):
    """One panel: ``lines`` [(curve or None, color, linestyle, label)], the test data, axes."""
    drawn = 0
    for c, color, ls, label, *marker in lines:
        if c is not None:
            _draw(ax, c, color, ls, label, *marker)
            drawn += 1
    _overlay(ax, measured, theta0, settings, rpm)
    ax.axhline(0.0, color="0.7", lw=0.8, zorder=0)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("advance ratio mu")
    ax.grid(alpha=0.3)
    ax.set_xlim(0.0, max(settings.mus) + 0.02)
    if not drawn:
        ax.text(0.5, 0.5, "not computed in this run", ha="center", va="center",
                transform=ax.transAxes, color="0.5", fontsize=9)
    elif drawn > 8:  # with the rotor's lag modes (up to four curves per branch): two columns,
        # small type and a translucent frame, so the legend does not hide the curves it names
        ax.legend(fontsize=5.5, loc="best", ncol=2, framealpha=0.5)
    else:
        ax.legend(fontsize=7, loc="best")


def _finish_figure(fig, axes, title, stem, formats, dpi) -> list:
    axes[0].set_ylabel("lag damping sigma [1/s]")
    fig.suptitle(title, fontsize=10)
    fig.text(0.5, 0.01, FIGURE_NOTE, ha="center", fontsize=7, color="0.35")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    files = []
    for ext in formats:
        path = f"{stem}.{ext}"
        # no CreationDate in the PDF, so the same curves give the same file
        fig.savefig(path, dpi=dpi, metadata={"CreationDate": None} if ext == "pdf" else None)
        files.append(path)
    plt.close(fig)
    return files


def plot_seed_figures(curves: dict, out_dir, settings: FigureSettings, rpm: float, measured=None,
                      formats=("png", "pdf"), dpi=110, rotor_curves=None) -> list:
    """Draw Figs. 6-10 from ``curves`` ({(analysis, aero, theta0): Curve}) of the rotor at
    ``rpm`` [rev/min], with the ``measured`` points (casrotor.seed.testdata.TestData) that
    match each panel's conditions, and the ``rotor_curves`` ({rotor lag mode: curves},
    casrotor.seed.curves.rotor_curve_sets) where there are; returns the files written."""
    files = []
    common = (f"alpha_s = {settings.alpha_s_deg:g} deg, R = {settings.coupling:g}, "
              f"{rpm:.0f} rpm, nominal rotor")
    for aero in THEORIES:
        fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.0), sharey=False)
        for ax, part, theta0 in zip(axes, "ab", (0.0, 3.0)):
            lines = [(curves.get((a.key, aero, theta0)), a.color, a.linestyle, a.label)
                     for a in ANALYSES + EXTRA_ANALYSES]
            lines += [ln for a in ANALYSES + EXTRA_ANALYSES
                      for ln in _rotor_lines(rotor_curves, (a.key, aero, theta0), a.color, a.label)]
            _panel(ax, lines, f"({part}) theta0 = {theta0:g} deg", measured, theta0, settings, rpm)
        name = THEORY_FIGURE[aero]
        title = f"Fig. {name[3:]} (casrotor): structural modelling, {THEORY_LABELS[aero]}; {common}"
        files += _finish_figure(fig, axes, title, os.path.join(out_dir, name), formats, dpi)
    for theta0, name in COLLECTIVE_FIGURE.items():
        fig, axes = plt.subplots(1, 3, figsize=(13.0, 4.0))
        for ax, part, key in zip(axes, "abc", AERO_PANELS):
            theories = THEORIES + tuple(t for t in EXTRA_THEORIES if t in settings.theories)
            lines = [(curves.get((key, aero, theta0)), *THEORY_STYLES[aero], THEORY_LABELS[aero])
                     for aero in theories]
            lines += [ln for aero in theories for ln in _rotor_lines(
                rotor_curves, (key, aero, theta0), THEORY_STYLES[aero][0], THEORY_LABELS[aero])]
            _panel(ax, lines, f"({part}) {ANALYSIS_BY_KEY[key].label}", measured, theta0, settings, rpm)
        title = (f"Fig. {name[3:]} (casrotor): aerodynamic modelling, theta0 = {theta0:g} deg; "
                 f"{common}")
        files += _finish_figure(fig, axes, title, os.path.join(out_dir, name), formats, dpi)
    return files
