# SPDX-License-Identifier: GPL-2.0-or-later
"""The uncertainty of a metric, defined once: its parts, how they combine,
and when a difference or a finding is decided by them.

docs/uncertainty.md restates every formula with its reasons. In short:

Discretisation (a resolution ladder, spacing h_1 < h_2 < h_3 of one column
whose rungs differ in h only): with f(h) = f_inf + C h^p the three finest
rungs give the observed order p from

    (f_3 - f_2) / (f_2 - f_1) = (h_3^p - h_2^p) / (h_2^p - h_1^p),

solved by bisection (the right-hand side grows with p), then
C = (f_2 - f_1) / (h_2^p - h_1^p) and f_inf = f_1 - C h_1^p (Richardson's
extrapolation with unequal ratios). The ladder is *converged* for that
metric when its differences keep one sign (monotone) and
P_MIN <= p <= P_MAX. Then the discretisation uncertainty of the rung at h is
Roache's grid convergence index, F_s |f(h) - f_inf| / |f_inf| with F_s = 1.25
(three or more rungs). Otherwise the ladder does not show its order, and,
after Eca and Hoekstra (2014), the uncertainty is the spread of the rungs,
Delta_M = max f - min f: 1.25 Delta_M / |f(h)| when the differences keep
one sign but fall faster than any order (p > P_MAX), 3 Delta_M / |f(h)|
when they change sign or p < P_MIN.

Packing noise (DEM): the sample standard deviation (n - 1) of the metric
over n packings at the case's settings, relative to their mean; that is the
uncertainty of one run.

A lever (wall speed, step, stiffness ...): |f_case - f_ref| / |f_ref|, the
change from the case's rung to the ladder's most accurate one.

Combined: u = sqrt(sum of the squared parts), relative to the value.
A difference x - y is *resolved* when |x - y| > K_COVERAGE sqrt(u_x^2 + u_y^2)
(absolute u), K_COVERAGE = 2. A finding's criterion with margin m (m > 0:
it holds) and uncertainty u of m: holds when m > 2u, fails when m < -2u,
undecided between.

The file of a case set: `<case folder>/uncertainty.json`, written by
scripts/convergence (merge_parts, one column and solver at a time, under a
lock), read by scripts/compare (load).
"""

import datetime as _dt
import json
import math
import os
import subprocess

from collapse.locks import Lock, write_atomic

FILE_NAME = "uncertainty.json"
P_MIN, P_MAX = 0.5, 4.0       # accepted observed orders (below: not converging; above: not asymptotic)
GCI_SAFETY_3 = 1.25           # Roache's safety factor with three or more rungs
GCI_SAFETY_2 = 3.0            # and on the spread of a ladder without an order (Eca and Hoekstra 2014)
K_COVERAGE = 2.0              # a difference is resolved beyond K sigma of the difference
# the metrics the file carries (keys of collapse.metrics.run_metrics)
METRICS = ("hf_over_hi", "hf_over_h0", "hf_over_ri", "rf_over_ri", "r99_over_ri", "dE_over_Epi",
           "Ef_over_Ed")


# ------------------------------------------------------------ discretisation
def observed_order(h, f):
    """p of f = f_inf + C h^p through three rungs (h ascending: finest first).
    NaN when the differences change sign or vanish (no order)."""
    (h1, h2, h3), (f1, f2, f3) = h, f
    e21, e32 = f2 - f1, f3 - f2
    if not (h1 < h2 < h3) or e21 == 0 or e32 == 0 or (e21 > 0) != (e32 > 0):
        return math.nan
    target = e32 / e21

    def ratio(p):
        return (h3 ** p - h2 ** p) / (h2 ** p - h1 ** p)

    lo, hi = 1e-3, 20.0
    if not ratio(lo) <= target <= ratio(hi):
        return lo if target < ratio(lo) else hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if ratio(mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def richardson(h, f):
    """The discretisation analysis of one metric over a resolution ladder.

    h, f: the rungs' spacings and values (any order, at least two). Returns
    dict(order, extrapolated, converged, monotone, error(h) -> relative
    discretisation uncertainty of the rung at h (GCI), spacing_for(tol) ->
    the spacing whose GCI is tol, rungs)."""
    pts = sorted((float(x), float(y)) for x, y in zip(h, f) if math.isfinite(y))
    hs, fs = [p[0] for p in pts], [p[1] for p in pts]
    d = [b - a for a, b in zip(fs, fs[1:])]
    monotone = len(d) >= 1 and all(x != 0 for x in d) and len({x > 0 for x in d}) == 1
    p, f_inf, C = math.nan, math.nan, math.nan
    if len(pts) >= 3:
        p = observed_order(hs[:3], fs[:3])
        if math.isfinite(p):
            C = (fs[1] - fs[0]) / (hs[1] ** p - hs[0] ** p)
            f_inf = fs[0] - C * hs[0] ** p
    converged = monotone and math.isfinite(p) and P_MIN <= p <= P_MAX and f_inf != 0

    spread = (max(fs) - min(fs)) if fs else math.nan   # Delta_M, the largest difference between rungs

    def error(at):
        if len(hs) < 2:
            return math.nan
        i = min(range(len(hs)), key=lambda k: abs(hs[k] - at))
        if converged:
            return GCI_SAFETY_3 * abs(fs[i] - f_inf) / abs(f_inf)
        if not fs[i]:
            return math.nan
        # the ladder does not show an order (Eca and Hoekstra 2014): faster
        # than any (monotone, p > P_MAX), 1.25 Delta_M; else 3 Delta_M
        fast = monotone and math.isfinite(p) and p > P_MAX
        return (GCI_SAFETY_3 if fast else GCI_SAFETY_2) * spread / abs(fs[i])

    def spacing_for(tol):
        """The spacing whose GCI is `tol` (converged ladders only, else NaN)."""
        if not converged or C == 0:
            return math.inf if converged else math.nan
        return (tol * abs(f_inf) / (GCI_SAFETY_3 * abs(C))) ** (1.0 / p)

    return {"order": p, "extrapolated": f_inf, "converged": converged, "monotone": monotone,
            "error": error, "spacing_for": spacing_for, "rungs": list(zip(hs, fs))}


# ------------------------------------------------------------ noise, combination
def packing_sigma(values):
    """Sample standard deviation over packings relative to their mean (n >= 2), else NaN."""
    v = [x for x in values if math.isfinite(x)]
    if len(v) < 2:
        return math.nan
    mean = sum(v) / len(v)
    if mean == 0:
        return math.nan
    return math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1)) / abs(mean)


def combine(parts):
    """Relative parts {name: u} -> sqrt(sum u^2); NaN when no part is known."""
    known = [u for u in parts.values() if u is not None and math.isfinite(u)]
    return math.sqrt(sum(u * u for u in known)) if known else math.nan


def resolved(x, ux, y, uy):
    """True / False whether x - y is resolved by the absolute uncertainties
    ux, uy; None when either is unknown."""
    if not all(math.isfinite(v) for v in (x, y, ux, uy)):
        return None
    return abs(x - y) > K_COVERAGE * math.hypot(ux, uy)


def judge(margins):
    """A finding from its criteria [(margin, u)] (margin > 0: the criterion
    holds; u its absolute uncertainty, NaN if unknown): "holds" when every
    margin exceeds 2u, "fails" when one is below -2u, else "undecided".
    With an unknown u a criterion counts by its sign alone."""
    if not margins:
        return "n/a"
    state = []
    for m, u in margins:
        k = K_COVERAGE * u if math.isfinite(u) else 0.0
        state.append("holds" if m > k else "fails" if m < -k else "undecided")
    if "fails" in state:
        return "fails"
    return "holds" if all(s == "holds" for s in state) else "undecided"


# ------------------------------------------------------------ the set's file
class Uncertainty:
    """The uncertainty file of a case set, read: rel(solver, column, metric)
    is the combined relative uncertainty (NaN where nothing is known)."""

    def __init__(self, data, path):
        self.data, self.path = data, path

    def parts(self, solver, column, metric):
        entry = self.data.get("columns", {}).get(column, {}).get(solver, {})
        out = {}
        for name, p in entry.items():
            u = p.get("relative", {}).get(metric)
            if u is not None:
                out[name] = float(u)
        return out

    def rel(self, solver, column, metric):
        return combine(self.parts(solver, column, metric))

    def absolute(self, solver, column, metric, value):
        return self.rel(solver, column, metric) * abs(value) if math.isfinite(value) else math.nan

    def describe(self):
        """One line per column and solver: the parts and where they come from."""
        out = []
        for column, solvers in sorted(self.data.get("columns", {}).items()):
            for solver, parts in sorted(solvers.items()):
                desc = "; ".join(f"{n} ({p.get('source', '')}, {p.get('date', '')})" for n, p in sorted(parts.items()))
                out.append(f"{column} {solver.upper()}: {desc}")
        return out


def load(set_dir):
    """The set's Uncertainty, or None when the folder has no file."""
    path = os.path.join(set_dir, FILE_NAME)
    if not os.path.exists(path):
        return None
    with open(path) as fh:
        return Uncertainty(json.load(fh), path)


def _commit():
    try:
        here = os.path.dirname(os.path.abspath(__file__))
        return subprocess.run(["git", "-C", here, "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=10).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def merge_parts(path, column, solver, parts, command):
    """Write the parts {name: {"relative": {metric: u}, ...details}} of one
    column and solver into the set's file, keeping every other entry; one
    process at a time (lock), the file replaced whole."""
    stamp = {"date": f"{_dt.datetime.now(_dt.timezone.utc):%Y-%m-%d}", "commit": _commit(),
             "command": command}
    with Lock(path):
        data = {}
        if os.path.exists(path):
            with open(path) as fh:
                data = json.load(fh)
        data.setdefault("about", "Relative uncertainty of each metric per column and solver, by part "
                                 "(docs/uncertainty.md). Made by scripts/convergence; re-made by re-running it.")
        entry = data.setdefault("columns", {}).setdefault(column, {}).setdefault(solver, {})
        for name, p in parts.items():
            entry[name] = {**p, **stamp}
        write_atomic(path, json.dumps(_json_safe(data), indent=1, sort_keys=True) + "\n")


def _json_safe(v):
    """NaN and infinities as null (JSON has neither)."""
    if isinstance(v, dict):
        return {k: _json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_json_safe(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v
