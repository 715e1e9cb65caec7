# SPDX-License-Identifier: GPL-2.0-or-later
"""Figures 3-8 of the seed paper and summary.md for one case set.

make_all(results_dir, cases) reads whatever solver outputs exist under
results_dir (paths from output_path), computes the metrics of
collapse.metrics, and writes fig3.png ... fig8.png, fig5-8 .csv and
summary.md. A missing or unreadable output is reported as n/a; it never stops
the figures.
"""

import csv
import datetime as _dt
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from collapse import metrics as M  # noqa: E402
from collapse import uncertainty as U  # noqa: E402
from collapse.clock import hms  # noqa: E402
from collapse.locks import atomic, write_atomic  # noqa: E402
from collapse.output import RunFile  # noqa: E402

# "dem" is the DEM run by LIGGGHTS (liggghts-collapse), "lammps" the same
# DEM styles run by LAMMPS (lammps-collapse); KIND is the method of each.
SOLVERS = ("sph", "dem", "lammps")
DEFAULT_SOLVERS = ("sph", "dem")
KIND = {"sph": "sph", "dem": "dem", "lammps": "dem"}
LABEL = {"sph": "SPH", "dem": "DEM", "lammps": "DEM (LAMMPS)"}
COLOR = {"sph": "tab:red", "dem": "0.45", "lammps": "tab:blue"}
MARKER = {"sph": "o", "dem": "s", "lammps": "^"}
# a small shift in a per solver in figures 5 and 7, so that error bars at one a do not hide each other
A_SHIFT = {"sph": -0.015, "dem": 0.015, "lammps": 0.045}

# Where each solver's output lives, relative to the results directory of the
# set ({case} is the case file's stem, e.g. a2.0). The one place to change it.
OUTPUT_PATTERN = {
    "sph": "sph_{case}.h5",
    "dem": "dem_{case}/dem.h5",
    "lammps": "lammps_{case}/dem.h5",
}
# Repose angles of the geometric reference when no run of the set says
# otherwise: the seed's DEM grain friction angle and SPH friction angle. The
# figures and the summary use the angles of the set's own cases
# (metrics.reference_angles, set_reference_angles).
DEFAULT_REFERENCE_ANGLES = (("DEM grain friction", 24.0), ("SPH friction angle", 30.0))
REFERENCE_STYLES = ((":", "k"), ("--", "k"), ("-.", "0.55"), ((0, (5, 2, 1, 2, 1, 2)), "0.55"),
                    ((0, (1, 3)), "0.3"))
SLAB_SIZES = 1.0          # side views show |y| < SLAB_SIZES * particle size
SLIGHTLY = 0.25           # "slightly larger": by less than this fraction
A_SMALL, A_LARGE = 0.55, 2.0


def shown_solvers(loaded):
    """The solvers of the figures and tables: SPH and DEM always (n/a when
    missing), the LAMMPS DEM when it has at least one run."""
    return [s for s in SOLVERS if s in DEFAULT_SOLVERS
            or any(v is not None for (so, _c), v in loaded.items() if so == s)]


def output_path(results_dir, solver, case):
    return os.path.join(results_dir, OUTPUT_PATTERN[solver].format(case=case))


# ---------------------------------------------------------------- helpers
def _finite(*v):
    return all(isinstance(x, (int, float, np.floating)) and math.isfinite(x) for x in v)


def _fmt(v, digits=4):
    if v is None or not _finite(v):
        return "n/a"
    return f"{v:.{digits}g}"


def _rel(dem, sph):
    if not _finite(dem, sph) or sph == 0:
        return math.nan
    return (dem - sph) / abs(sph)


def _write_csv(path, header, rows):
    """Written whole or not at all (locks.atomic)."""
    with atomic(path) as tmp:
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            for row in rows:
                w.writerow(["" if (isinstance(v, float) and not math.isfinite(v)) else
                            (f"{v:.8g}" if isinstance(v, float) else v) for v in row])


def _savefig(fig, path):
    """A figure written whole or not at all (locks.atomic); a legend placed
    outside the axes is kept in the picture."""
    with atomic(path) as tmp:
        fig.savefig(tmp, dpi=130, format="png", bbox_inches="tight")


def _u(unc, solver, case, key, value):
    """The absolute uncertainty of one metric of one run (NaN when unknown):
    the set's file (collapse.uncertainty) for the solver's method."""
    if unc is None or not _finite(value):
        return math.nan
    return unc.absolute(KIND.get(solver, solver), case, key, value)


def _pm(v, u, digits=4):
    """v, or v +- u when u is known."""
    return _fmt(v, digits) + (f" ± {u:.2g}" if _finite(u) and _finite(v) else "")


def _interp_finite(x, xs, ys):
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    ok = np.isfinite(xs) & np.isfinite(ys)
    if ok.sum() == 0:
        return math.nan
    xs, ys = xs[ok], ys[ok]
    o = np.argsort(xs)
    if x < xs[o][0] or x > xs[o][-1] * (1 + 1e-9):
        return math.nan
    return float(np.interp(x, xs[o], ys[o]))


def load_metrics(results_dir, cases):
    """{(solver, case): metrics dict or None}, and {(solver, case): reason}."""
    out, why = {}, {}
    for case, _a, _path in cases:
        for solver in SOLVERS:
            p = output_path(results_dir, solver, case)
            if not os.path.exists(p):
                out[solver, case], why[solver, case] = None, "no output"
                continue
            try:
                m = M.run_metrics(p)
                if m["solver"] != KIND[solver]:
                    raise ValueError(f"file says solver {m['solver']!r}")
                out[solver, case] = m
            except Exception as e:  # a broken file must not stop the figures
                out[solver, case], why[solver, case] = None, f"unreadable: {e}"
    return out, why


def set_reference_angles(loaded):
    """[(label, theta_deg)] of the set: the reference_angles of its runs,
    each distinct (label, angle to 0.1 deg) once, in the order met; the
    seed's defaults when no run is loaded."""
    out, seen = [], set()
    for m in loaded.values():
        for label, th in (m or {}).get("reference_angles", []):
            key = (label, round(th, 1))
            if key not in seen:
                seen.add(key)
                out.append((label, th))
    return out or list(DEFAULT_REFERENCE_ANGLES)


def _ref_tag(th):
    return f"geometric_theta{th:.1f}".rstrip("0").rstrip(".")


def _case_for(cases, a):
    for case, ca, _p in cases:
        if ca is not None and abs(ca - a) < 1e-6:
            return case
    return None


def final_frame_index(rf, t_f):
    """Index into rf.frames of the frame that shows the final deposit: the
    first frame at or after the deposit formed (t_f, metrics.run_metrics),
    the last frame when t_f is unknown or later than every frame."""
    if _finite(t_f):
        later = [f.index for f in rf.frames if f.time >= t_f * (1 - 1e-9)]
        if later:
            return later[0]
    return len(rf.frames) - 1 if rf.frames else -1


# ---------------------------------------------------------------- figures
def _side_view(ax, path, solver, which, title):
    """Particles with |y| < slab of one frame, to scale, in units of r_i."""
    with RunFile(path) as rf:
        geo = M.case_geometry(rf.case, KIND[solver])
        if not rf.frames:
            ax.text(0.5, 0.5, "no frames", ha="center", transform=ax.transAxes)
            return math.nan, 0.0
        fr = rf.frame(which)
        info = rf.frames[which]
    s, r_i = geo["size"], geo["r_i"]
    pos = np.asarray(fr["position"], float)[M.granular_mask(fr)]
    if KIND[solver] == "dem" and "radius" in fr:
        diam = 2 * np.asarray(fr["radius"], float).reshape(-1)[M.granular_mask(fr)]
    else:
        diam = np.full(len(pos), s)
    sel = np.abs(pos[:, 1]) < SLAB_SIZES * s
    xy = np.column_stack([pos[sel, 0], pos[sel, 2]]) / r_i
    d = diam[sel] / r_i
    ax.add_collection(EllipseCollection(d, d, np.zeros(len(d)), units="xy", offsets=xy,
                                        transOffset=ax.transData, facecolors=COLOR[solver],
                                        edgecolors="k", linewidths=0.2))
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    reach = float(np.max(np.abs(xy[:, 0]) + 0.5 * d)) if len(d) else 0.0
    return info.time, reach


def fig_side(results_dir, case, a, fname, loaded):
    xmax, zmax = 1.5, 1.1 * a
    for solver in shown_solvers(loaded):
        m = loaded.get((solver, case)) if case else None
        if m is not None and _finite(m["rf_over_ri"]):
            xmax = max(xmax, 1.15 * m["rf_over_ri"])
    panel_h = 4.6 * zmax / (2 * xmax) + 0.7
    shown = shown_solvers(loaded)
    fig, axes = plt.subplots(2, len(shown), figsize=(5 * len(shown), 2 * panel_h + 0.8), sharex=True,
                             sharey=True, squeeze=False)
    for j, solver in enumerate(shown):
        m = loaded.get((solver, case)) if case else None
        final = -1
        if m is not None:
            with RunFile(m["path"]) as rf:
                final = final_frame_index(rf, m["t_f"])
        for i, (which, lab) in enumerate(((0, "initial"), (final, "final"))):
            ax = axes[i][j]
            if m is None:
                ax.text(0.5, 0.5, f"{LABEL[solver]}: n/a", ha="center", va="center",
                        transform=ax.transAxes)
                continue
            t, reach = _side_view(ax, m["path"], solver, which, "")
            xmax = max(xmax, min(1.05 * reach, 4.0 * xmax))
            tn = t / m["t_f"] if _finite(t, m["t_f"]) and m["t_f"] > 0 else math.nan
            ax.set_title(f"{LABEL[solver]} {lab}, t_n = {_fmt(tn, 3)}", fontsize=9)
            if i == 1 and m.get("profile_final") is not None:
                p = m["profile_final"]
                rr = np.concatenate([-p.r[::-1], p.r]) / m["r_i"]
                hh = np.concatenate([p.h[::-1], p.h]) / m["r_i"]
                ax.plot(rr, hh, "k-", lw=0.8, label="surface h(r)")
    for ax in axes.ravel():
        ax.set_xlim(-xmax, xmax)
        ax.set_ylim(0, zmax)
        ax.set_aspect("equal")
    for ax in axes[-1]:
        ax.set_xlabel("x / r_i  (slice |y| < one particle size)")
    for ax in axes[:, 0]:
        ax.set_ylabel("z / r_i")
    fig.suptitle(f"Initial column and final deposit, a = {a}")
    fig.tight_layout()
    _savefig(fig, os.path.join(results_dir, fname))
    plt.close(fig)


def fig5(results_dir, cases, loaded, unc=None):
    rows = []
    for case, a, _p in cases:
        for solver in shown_solvers(loaded):
            m = loaded.get((solver, case))
            if m is not None:
                rows.append((solver, a, m["hf_over_hi"], m["hf_over_ri"], m["rf_over_ri"],
                             m.get("hf_over_h0", math.nan), m.get("r99_over_ri", math.nan))
                            + tuple(_u(unc, solver, case, k, m.get(k, math.nan))
                                    for k in ("hf_over_hi", "rf_over_ri", "r99_over_ri")))
    avals = sorted({a for _c, a, _p in cases if a is not None})
    angles = set_reference_angles(loaded)
    for _label, th in angles:
        for a in avals:
            d = M.geometric_deposit(a, th)
            rows.append((_ref_tag(th), a, d["hf_over_hi"], d["h_f"], d["r_f"]) + (math.nan,) * 5)
    for a in avals:
        hl = float(M.lube_height(a))
        rows.append(("lube2004", a, hl / a, hl, float(M.lube_runout(a))) + (math.nan,) * 5)
    _write_csv(os.path.join(results_dir, "fig5.csv"),
               ["solver", "a", "hf_over_hi", "hf_over_ri", "rf_over_ri", "hf_over_h0",
                "r99_over_ri", "u_hf_over_hi", "u_rf_over_ri", "u_r99_over_ri"], rows)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ag = np.linspace(0.3, max(2.3, max(avals, default=2.0) + 0.3), 201)   # past the largest a of the set (a = 3 in the dynamic sets)
    for (label, th), (ls, col) in zip(angles, REFERENCE_STYLES):
        g = [M.geometric_deposit(a, th) for a in ag]
        lab = f"geometric, {th:.1f} deg ({label})"
        ax1.plot(ag, [d["hf_over_hi"] for d in g], color=col, ls=ls, lw=1, label=lab)
        ax2.plot(ag, [d["r_f"] for d in g], color=col, ls=ls, lw=1, label=lab)
    ax1.plot(ag, M.lube_height(ag) / ag, "b-", lw=1, label="Lube et al. 2004 (dynamic)")
    ax2.plot(ag, M.lube_runout(ag), "b-", lw=1, label="Lube et al. 2004 (dynamic)")
    for solver, mk in ((so, MARKER[so]) for so in shown_solvers(loaded)):
        pts = [(r[1], r[2], r[4], r[6], r[7], r[8], r[9]) for r in rows if r[0] == solver]
        if pts:
            a_, h_, rf_, r99_, uh, ur, u99 = (np.array(v, float) for v in zip(*pts))
            a_ = a_ + A_SHIFT[solver]
            bars = dict(capsize=3, elinewidth=1, ls="none")   # error bars: +- u (collapse.uncertainty)
            ax1.errorbar(a_, h_, yerr=_bars(uh), fmt=mk, color=COLOR[solver], ms=7, label=LABEL[solver], **bars)
            ax2.errorbar(a_, rf_, yerr=_bars(ur), fmt=mk, color=COLOR[solver], ms=7, label=f"{LABEL[solver]} r_f", **bars)
            ax2.errorbar(a_, r99_, yerr=_bars(u99), fmt=mk, color=COLOR[solver], ms=7, mfc="none",
                         label=f"{LABEL[solver]} r_99 (99 % of the mass)", **bars)
    ax1.set(xlabel="a = h_i / r_i", ylabel="h_f / h_i", title="(a) final height")
    ax2.set(xlabel="a = h_i / r_i", ylabel="r_f / r_i", title="(b) runout")
    # legends below the axes: they never cover a point
    for ax in (ax1, ax2):
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    _uncertainty_note(fig, unc)
    fig.tight_layout()
    _savefig(fig, os.path.join(results_dir, "fig5.png"))
    plt.close(fig)
    return rows


def fig6(results_dir, cases, loaded):
    case = _case_for(cases, A_LARGE)
    rows = []
    fig, ax = plt.subplots(figsize=(6, 4))
    for solver in shown_solvers(loaded):
        m = loaded.get((solver, case)) if case else None
        if m is None or "history" not in m:
            continue
        h = m["history"]
        ok = np.isfinite(h["t_n"]) & np.isfinite(h["h_center_over_hi"]) & \
            np.isfinite(h["h_corner_over_hi"])
        for tn, hc, hk in zip(h["t_n"][ok], h["h_center_over_hi"][ok], h["h_corner_over_hi"][ok]):
            rows.append((solver, float(tn), float(hc), float(hk)))
        ax.plot(h["t_n"][ok], h["h_center_over_hi"][ok], "-o", ms=3, color=COLOR[solver],
                label=f"{LABEL[solver]} centre")
        ax.plot(h["t_n"][ok], h["h_corner_over_hi"][ok], "--^", ms=3, color=COLOR[solver],
                label=f"{LABEL[solver]} corner (r = r_i - s)")
    _write_csv(os.path.join(results_dir, "fig6.csv"),
               ["solver", "t_n", "h_center_over_hi", "h_corner_over_hi"], rows)
    if not rows:
        ax.text(0.5, 0.5, "n/a", ha="center", transform=ax.transAxes)
    else:
        ax.legend(fontsize=8)
    ax.set(xlabel="t_n = t / t_f", ylabel="h / h_i", title=f"Height evolution, a = {A_LARGE}")
    fig.tight_layout()
    _savefig(fig, os.path.join(results_dir, "fig6.png"))
    plt.close(fig)
    return rows


def fig7(results_dir, cases, loaded, unc=None):
    rows = []
    for case, a, _p in cases:
        for solver in shown_solvers(loaded):
            m = loaded.get((solver, case))
            if m is not None and _finite(m["dE_over_Epi"]):
                rows.append((solver, a, m["dE_over_Epi"], _u(unc, solver, case, "dE_over_Epi", m["dE_over_Epi"])))
    avals = sorted({a for _c, a, _p in cases if a is not None})
    angles = set_reference_angles(loaded)
    for _label, th in angles:
        for a in avals:
            rows.append((_ref_tag(th), a, M.geometric_deposit(a, th)["dE_over_Epi"], math.nan))
    _write_csv(os.path.join(results_dir, "fig7.csv"), ["solver", "a", "dE_over_Epi", "u_dE_over_Epi"], rows)
    fig, ax = plt.subplots(figsize=(6, 4))
    ag = np.linspace(0.3, max(2.3, max(avals, default=2.0) + 0.3), 201)   # past the largest a of the set (a = 3 in the dynamic sets)
    for (label, th), (ls, col) in zip(angles, REFERENCE_STYLES):
        ax.plot(ag, [M.geometric_deposit(a, th)["dE_over_Epi"] for a in ag], color=col, ls=ls,
                lw=1, label=f"geometric, {th:.1f} deg ({label})")
    for solver, mk in ((so, MARKER[so]) for so in shown_solvers(loaded)):
        pts = [(r[1], r[2], r[3]) for r in rows if r[0] == solver]
        if pts:
            a_, e_, ue = (np.array(v, float) for v in zip(*pts))
            a_ = a_ + A_SHIFT[solver]
            ax.errorbar(a_, e_, yerr=_bars(ue), fmt=mk, color=COLOR[solver], ms=7, label=LABEL[solver],
                        capsize=3, elinewidth=1, ls="none")
    ax.set(xlabel="a = h_i / r_i", ylabel="dE / E_pi", title="Normalised energy dissipation")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    _uncertainty_note(fig, unc)
    fig.tight_layout()
    _savefig(fig, os.path.join(results_dir, "fig7.png"))
    plt.close(fig)
    return rows


def _bars(u):
    """yerr for errorbar: the uncertainties, 0 where unknown (no bar)."""
    u = np.asarray(u, float)
    return np.where(np.isfinite(u), u, 0.0)


def _uncertainty_note(fig, unc):
    fig.text(0.01, 0.0, "error bars: ± u (docs/uncertainty.md)" if unc is not None
             else "no uncertainty known for this set (no uncertainty.json)", fontsize=6, color="0.4")


def fig8(results_dir, cases, loaded):
    rows = []
    fig, ax = plt.subplots(figsize=(6, 4))
    for case, a, _p in cases:
        m = loaded.get(("dem", case))
        if m is None or "share" not in m:
            continue
        sh = m["share"]
        ok = np.isfinite(sh["t_n"]) & np.isfinite(sh["Ef_over_Ed"])
        for tn, v in zip(sh["t_n"][ok], sh["Ef_over_Ed"][ok]):
            rows.append((a, float(tn), float(v)))
        if ok.any():
            ax.plot(sh["t_n"][ok], sh["Ef_over_Ed"][ok], "-", label=f"a = {a}")
    _write_csv(os.path.join(results_dir, "fig8.csv"), ["a", "t_n", "Ef_over_Ed"], rows)
    if rows:
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "n/a (no DEM dissipation tallies)", ha="center", transform=ax.transAxes)
    ax.set(xlabel="t_n = t / t_f", ylabel="E_f / E_d", title="DEM friction share of dissipation")
    fig.tight_layout()
    _savefig(fig, os.path.join(results_dir, "fig8.png"))
    plt.close(fig)
    return rows


# ---------------------------------------------------------------- findings
def _verdict(flags):
    flags = [f for f in flags if f is not None]
    if not flags:
        return "n/a"
    return "holds" if all(flags) else "fails"


def final_deposit(m):
    """True when a run's last state is a final deposit: status completed and
    not flagged unsettled by the solver (settled = 0)."""
    return m is not None and m["status"] == "completed" and m.get("settled") != 0


def _margin(m, u):
    """A criterion's margin as evidence: m, and +- 2u when u is known."""
    return f"margin {m:+.3f}" + (f" ± {U.K_COVERAGE * u:.3f}" if _finite(u) else "")


def _finding_keeps_height(cases, loaded, unc):
    case = _case_for(cases, A_SMALL)
    crit, ev = [], []
    for solver in shown_solvers(loaded):
        m = loaded.get((solver, case)) if case else None
        if m is None or not _finite(m.get("hf_over_h0", math.nan)):
            continue
        tol = M.KEEPS_HEIGHT_TOLERANCE
        mg, u = m["hf_over_h0"] - (1 - tol), _u(unc, solver, case, "hf_over_h0", m["hf_over_h0"])
        crit.append((mg, u))
        ev.append(f"{LABEL[solver]} h_f/h_0 = {m['hf_over_h0']:.3f} (holds if >= {1 - tol:.3f}; {_margin(mg, u)})")
    return (f"The deposit keeps its height at a = {A_SMALL}", U.judge(crit), "; ".join(ev) or "no final deposit")


def _finding_cone(cases, loaded):
    case = _case_for(cases, A_LARGE)
    flags, ev = [], []
    for solver in shown_solvers(loaded):
        m = loaded.get((solver, case)) if case else None
        p = m.get("profile_final") if m else None
        if p is None or not _finite(m["h_f"], m["r_f"]) or m["h_f"] <= 0:
            continue
        ratio = p.at(0.2 * m["r_f"]) / m["h_f"]
        flags.append(ratio < 0.9)
        ev.append(f"{LABEL[solver]} h(0.2 r_f)/h_f = {ratio:.3f} (a cone has 0.8, holds if < 0.9)")
    return (f"The deposit at a = {A_LARGE} is a cone with a tip", _verdict(flags), "; ".join(ev) or "no final deposit")


def _finding_dem_runs_further(cases, loaded, unc):
    crit, ev = [], []
    for case, a, _p in cases:
        d, s = loaded.get(("dem", case)), loaded.get(("sph", case))
        if d is None or s is None or not _finite(d["rf_over_ri"], s["rf_over_ri"]):
            continue
        rel = _rel(d["rf_over_ri"], s["rf_over_ri"])
        # u of (d - s)/s from the two relative uncertainties
        ud = _u(unc, "dem", case, "rf_over_ri", d["rf_over_ri"]) / d["rf_over_ri"]
        us = _u(unc, "sph", case, "rf_over_ri", s["rf_over_ri"]) / s["rf_over_ri"]
        u = (1 + rel) * math.hypot(ud, us)
        crit += [(rel, u), (SLIGHTLY - rel, u)]
        ev.append(f"a = {a}: DEM {d['rf_over_ri']:.3f}, SPH {s['rf_over_ri']:.3f} r_i "
                  f"({100 * rel:+.1f} %" + (f" ± {100 * U.K_COVERAGE * u:.1f} %" if _finite(u) else "") + ")")
    return (f"DEM runout is slightly larger than SPH (by 0 to {100 * SLIGHTLY:g} %)",
            U.judge(crit), "; ".join(ev) or "no pair of final deposits")


def _finding_dissipation_grows(cases, loaded, unc):
    crit, ev = [], []
    for solver in shown_solvers(loaded):
        pts = sorted((a, loaded[solver, c]["dE_over_Epi"], _u(unc, solver, c, "dE_over_Epi", loaded[solver, c]["dE_over_Epi"]))
                     for c, a, _p in cases
                     if loaded.get((solver, c)) is not None
                     and _finite(loaded[solver, c]["dE_over_Epi"]))
        if len(pts) < 2:
            continue
        steps = [(v1 - v0, math.hypot(u0, u1)) for (_a0, v0, u0), (_a1, v1, u1) in zip(pts, pts[1:])]
        crit += steps
        ev.append(f"{LABEL[solver]}: " + ", ".join(f"{a}: {_pm(v, u, 3)}" for a, v, u in pts)
                  + " (smallest step " + _margin(*min(steps)) + ")")
    return ("dE/E_pi grows with a", U.judge(crit), "; ".join(ev) or "fewer than two final deposits")


def _findings_friction_share(cases, loaded, unc):
    """Findings 5 (E_f/E_d grows with time) and 6 (largest at a = 0.55)."""
    flags, ev, final, ufinal = [], [], {}, {}
    for case, a, _p in cases:
        m = loaded.get(("dem", case))
        if m is None or "share" not in m:
            continue
        sh = m["share"]
        v = [_interp_finite(tn, sh["t_n"], sh["Ef_over_Ed"]) for tn in (0.25, 0.5, 1.0)]
        if not all(_finite(x) for x in v):
            continue
        final[a] = v[-1]
        ufinal[a] = _u(unc, "dem", case, "Ef_over_Ed", v[-1])
        flags.append(v[0] <= v[1] + 0.01 and v[1] <= v[2] + 0.01 and v[2] > v[0])
        ev.append(f"a = {a}: " + ", ".join(f"{x:.3f}" for x in v))
    five = ("DEM E_f/E_d grows with time (values at t_n = 0.25, 0.5, 1)", _verdict(flags),
            ("; ".join(ev) or "no DEM dissipation tallies")
            + ("; the time trend within a run has no measured uncertainty" if unc is not None and ev else ""))
    if len(final) >= 2 and A_SMALL in final:
        crit = [(final[A_SMALL] - v, math.hypot(ufinal[A_SMALL], ufinal[a])) for a, v in final.items() if a != A_SMALL]
        verdict = U.judge(crit)
        ev6 = ", ".join(f"a = {a}: {_pm(v, ufinal[a], 3)}" for a, v in sorted(final.items())) \
            + " (smallest " + _margin(*min(crit)) + ")"
    else:
        verdict, ev6 = "n/a", ", ".join(f"a = {a}: {v:.3f}" for a, v in sorted(final.items())) or "n/a"
    return [five, (f"DEM E_f/E_d at t_n = 1 is largest at a = {A_SMALL}", verdict, ev6)]


def findings(cases, loaded, unc=None):
    """[(statement, verdict, evidence)] for the seed's qualitative findings.
    Only final deposits count (final_deposit); a run killed, diverged or
    stopped at t_max before settling is plotted but not judged. With the
    set's uncertainty (unc) each criterion's margin is weighed against 2u
    (collapse.uncertainty.judge: holds / fails / undecided); without it,
    and for the criteria it does not cover, by its sign."""
    loaded = {k: v for k, v in loaded.items() if final_deposit(v)}
    return [_finding_keeps_height(cases, loaded, unc), _finding_cone(cases, loaded),
            _finding_dem_runs_further(cases, loaded, unc), _finding_dissipation_grows(cases, loaded, unc)] \
        + _findings_friction_share(cases, loaded, unc)


# ---------------------------------------------------------------- summary
METRIC_ROWS = (
    ("h_0 / h_i (initial column, same surface)", "h0_over_hi", None),
    ("h_f / h_i", "hf_over_hi", "hf_over_hi"),
    ("h_f / h_0 (against its own initial surface)", "hf_over_h0", "hf_over_hi"),
    ("h_f / r_i", "hf_over_ri", "h_f"),
    ("h_corner / h_i (r = r_i - s)", "hcorner_over_hi", None),
    ("r_f / r_i (thickness < t_r)", "rf_over_ri", "r_f"),
    ("r_99 / r_i (99 % of the mass)", "r99_over_ri", None),
    ("dE / E_pi", "dE_over_Epi", "dE_over_Epi"),
    ("E_pi (J)", "E_pi", None),
    ("E_pf (J)", "E_pf", None),
    ("t_f (s)", "t_f", None),
)


def _metrics_section(results_dir, cases, loaded, unc):
    """The Metrics section of summary.md: per column every metric of both
    solvers (v ± u with the set's uncertainty), their difference (resolved or
    not) and the references."""
    L = ["", "## Metrics", "",
          "Values marked * come from a run that did not complete (status running, "
          "interrupted or diverged) or that reached t_max before settling (settled = 0): "
          "the state it reached, not a final deposit. Such runs are not used for the "
          "findings below.", ""]
    angles = set_reference_angles(loaded)
    thr = sorted({round(m["runout_threshold"] * 1e3, 6) for m in loaded.values()
                  if m is not None and _finite(m.get("runout_threshold", math.nan))})
    L += ["Runout threshold t_r = max(dem.d_p, sph.dx) of each case, the same for both solvers: "
          + (", ".join(f"{t:g} mm" for t in thr) or "n/a") + ". Reference angles (the cases' own "
          "materials): " + "; ".join(f"{lab} {th:.1f} deg" for lab, th in angles) + ".", ""]
    if unc is None:
        L += ["No uncertainty is known for this set (its case folder has no uncertainty.json; "
              "scripts/convergence makes it): the values are single runs, their differences not judged.", ""]
    else:
        L += [f"Uncertainty: `{os.path.basename(os.path.dirname(unc.path))}/{os.path.basename(unc.path)}` "
              "(docs/uncertainty.md). A value is given as v ± u, u the combined uncertainty of one run "
              "(its parts below); a difference is *resolved* when it exceeds 2 sqrt(u_SPH^2 + u_DEM^2), "
              "and a finding holds or fails only when its margin exceeds twice its uncertainty "
              "(else undecided). Parts measured:", ""]
        L += [f"- {line}" for line in unc.describe()] + [""]
    lmp = "lammps" in shown_solvers(loaded)
    for case, a, _p in cases:
        L += [f"### {case} (a = {a})", "",
              "| metric | SPH | DEM | rel. diff | "
              + " | ".join(f"geometric {th:.1f} deg" for _l, th in angles) + " | Lube 2004 |"
              + (" DEM (LAMMPS) | LAMMPS vs DEM |" if lmp else ""),
              "|---|---|---|---|" + "---|" * len(angles) + "---|" + ("---|---|" if lmp else "")]
        geo = {th: M.geometric_deposit(a, th) for _l, th in angles} if a else {}
        for label, key, gkey in METRIC_ROWS:
            s = loaded.get(("sph", case))
            d = loaded.get(("dem", case))
            sv = s.get(key, math.nan) if s else math.nan
            dv = d.get(key, math.nan) if d else math.nan
            gv = [(_fmt(geo[th][gkey]) if gkey and geo else "") for _l, th in angles]
            lube = ""
            if a and key in ("rf_over_ri", "r99_over_ri"):
                lube = _fmt(float(M.lube_runout(a)))
            elif a and key == "hf_over_ri":
                lube = _fmt(float(M.lube_height(a)))
            elif a and key == "hf_over_hi":
                lube = _fmt(float(M.lube_height(a)) / a)
            rel = _rel(dv, sv)
            star = {n: ("*" if m is not None and not final_deposit(m) and _finite(v) else "")
                    for n, m, v in (("s", s, sv), ("d", d, dv))}
            rs = "*" if star["s"] or star["d"] else ""
            us, ud = _u(unc, "sph", case, key, sv), _u(unc, "dem", case, key, dv)
            res = U.resolved(dv, ud, sv, us)
            rs += {True: " resolved", False: " unresolved", None: ""}[res]
            row = (f"| {label} | {_pm(sv, us)}{star['s']} | {_pm(dv, ud)}{star['d']} | "
                   f"{'n/a' if not _finite(rel) else f'{100 * rel:+.1f} %{rs}'} | "
                   + " | ".join(gv) + f" | {lube} |")
            if lmp:
                q = loaded.get(("lammps", case))
                qv = q[key] if q else math.nan
                qs = "*" if q is not None and not final_deposit(q) and _finite(qv) else ""
                rq = _rel(qv, dv)
                row += (f" {_fmt(qv)}{qs} | "
                        f"{'n/a' if not _finite(rq) else f'{100 * rq:+.1f} %'} |")
            L.append(row)
        d = loaded.get(("dem", case))
        if d is not None and "share" in d:
            v = _interp_finite(1.0, d["share"]["t_n"], d["share"]["Ef_over_Ed"])
            L.append(f"| E_f / E_d at t_n = 1 (DEM) | n/a | {_fmt(v)} | n/a | "
                     + " | ".join("" for _ in angles) + " | |" + (" | |" if lmp else ""))
        L.append("")
    return L


def summary_md(results_dir, set_name, cases, loaded, why, runs_info=None, unc=None):
    L = [f"# Collapse comparison: {set_name}", "",
         f"Generated {_dt.datetime.now(_dt.timezone.utc):%Y-%m-%d %H:%M UTC} from the outputs in "
         f"`{results_dir}`. Metric definitions: docs/metrics.md. Relative difference = "
         "(DEM - SPH) / |SPH|. Reference: the geometric repose model (truncated cone / cone "
         "at the angle given) and Lube et al. 2004 (dynamic collapse: runout fit on the r_f and "
         "r_99 rows, final-height fit on the h_f rows; docs/references.md).", "",
         "## Runs", "",
         "| solver | case | a | status | particles | steps | wall clock | t_f from | file |",
         "|---|---|---|---|---|---|---|---|---|"]
    for case, a, _p in cases:
        for solver in shown_solvers(loaded):
            m = loaded.get((solver, case))
            if m is None:
                reason = why.get((solver, case), "n/a")
                extra = (runs_info or {}).get((solver, case), "")
                L.append(f"| {LABEL[solver]} | {case} | {a} | n/a ({reason}{'; ' + extra if extra else ''})"
                         " | | | | | |")
                continue
            L.append(f"| {LABEL[solver]} | {case} | {a} | {m['status']} | {_fmt(m['particles'], 8)} | "
                     f"{_fmt(m['steps'], 10)} | {hms(m['wall_clock_seconds'])} | {m['t_f_method']} | "
                     f"`{os.path.relpath(m['path'], results_dir)}` |")
    L += _metrics_section(results_dir, cases, loaded, unc)
    L += ["## The seed paper's findings", "",
          "Judged on final deposits only: runs with status completed that did not stop "
          "unsettled at t_max. Criteria: docs/metrics.md.", "",
          "| # | finding | verdict | evidence |", "|---|---|---|---|"]
    for i, (stmt, verdict, ev) in enumerate(findings(cases, loaded, unc), 1):
        L.append(f"| {i} | {stmt} | **{verdict}** | {ev} |")
    L.append("")
    text = "\n".join(L)
    write_atomic(os.path.join(results_dir, "summary.md"), text)
    return text


def make_all(results_dir, cases, set_name=None, runs_info=None, unc=None):
    """Write every figure, CSV and summary.md. cases: [(stem, a, case_path)];
    unc: the set's uncertainty (collapse.uncertainty.load), None if unknown."""
    os.makedirs(results_dir, exist_ok=True)
    cases = sorted(cases, key=lambda c: (c[1] is None, c[1] if c[1] is not None else 0, c[0]))
    loaded, why = load_metrics(results_dir, cases)
    fig_side(results_dir, _case_for(cases, A_SMALL), A_SMALL, "fig3.png", loaded)
    fig_side(results_dir, _case_for(cases, A_LARGE), A_LARGE, "fig4.png", loaded)
    fig5(results_dir, cases, loaded, unc)
    fig6(results_dir, cases, loaded)
    fig7(results_dir, cases, loaded, unc)
    fig8(results_dir, cases, loaded)
    return summary_md(results_dir, set_name or os.path.basename(os.path.abspath(results_dir)),
                      cases, loaded, why, runs_info, unc)
