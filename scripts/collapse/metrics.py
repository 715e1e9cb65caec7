# SPDX-License-Identifier: GPL-2.0-or-later
"""Deposit and energy metrics of a column-collapse run, defined once.

Everything here works from the run file alone (output.RunFile): the case
geometry comes from the `case_toml` root attribute. docs/metrics.md restates
every definition with the reasons for each choice.

Notation: r_i initial radius, h_i initial height, a = h_i / r_i, s the
particle size (DEM: diameter d_p, SPH: spacing dx), z up from the base z = 0,
the column axis at x = y = 0.

Free surface h(r)  (surface_profile)
    1. Top of each particle: z + radius (DEM, per-particle `radius` field,
       else d_p/2) or z + dx/2 (SPH).
    2. Square columns of side c = 2 s on the base plane, one centred on the
       axis. A column's surface height H is the k-th highest top in it (k = 2:
       one particle perched on the surface does not count); a column holding
       fewer than min_count = 2 particles has H = 0 (no deposit there).
    3. Each column is placed at a radius: a filled column at the radius of
       the particle that gave its H (so a sloping surface is not shifted by
       where in the column the highest particle sits), an empty one at its
       centre. h(r) is the mean of H over all columns -- empty ones included,
       as 0 -- placed in a ring of width c/2; the ring's radius is the mean
       radius of its columns. Columns have equal area, so this is the
       azimuthal average of the surface height. A stray particle changes one
       column at most, and a ring of radius r has about pi r / c columns, so
       it cannot make a ring look covered.
h_f  H of the column on the axis (|x|, |y| < c/2), last frame.
h_corner = h(r_i - s), linear interpolation between rings: the corner of the
     initial column, taken one particle size inside the initial wall so that
     the initial column gives h_i and not a value halfway down its smeared
     vertical edge.
r_f  runout: the radius beyond which the deposit is thinner than the runout
     threshold t_r = max(dem.d_p, sph.dx) of the case -- one length in metres
     for both solvers, the coarser of the two particle sizes, so that one
     solver's monolayer is not deposit for it and not for the other -- i.e.
     the outermost crossing of h(r) = t_r (linear interpolation between the
     outermost ring with h >= t_r and the next one). For a deposit whose
     continuum surface is H(r) this is where H(r) = t_r, not where H = 0: for
     a cone of angle theta the two differ by t_r / tan(theta).
r_99 runout without a threshold: the radius from the axis within which 99 %
     of the granular mass lies (particle centres, mass-weighted).
h_0  H of the column on the axis in the first frame (the initial column as
     the surface function sees it); h_f / h_0 compares each solver with its
     own initial surface.
t_f  time the deposit formed: the root attribute t_f when the solver wrote
     one; else the first output time after the last output at which the
     kinetic energy E_k + E_rot >= f * E_pi (f = [run] settle_ke_fraction,
     ignoring t < settle_min_time); if the energy never reached that level
     (slow quasi-static runs), the first time at which the potential energy
     is within 1 % of its total drop from its final value. t_n = t / t_f.
E_pi, E_pf  potential energy (sum m g z) at the first and the last output;
     dE/E_pi = (E_pi - E_pf) / E_pi.
E_f / E_d  DEM friction share, E_d = dissipated_friction + dissipated_damping
     + dissipated_rotational_resistance (cumulative), NaN while E_d = 0.

Reference lines (at the case's own angles, reference_angles)
    geometric_deposit(a, theta): the column's volume reshaped into a body at
    repose angle theta -- a truncated cone of height h_i (flat top of radius
    r_t = r_f - h_i / tan theta) when a <= sqrt(3) tan theta, else a cone,
    r_f = (3 r_i^2 h_i / tan theta)^(1/3), h_f = r_f tan theta.
    lube_runout(a): Lube et al. 2004, (r_f - r_i)/r_i = 1.24 a (a < 1.7),
    1.6 a^(1/2) (a >= 1.7).
    lube_height(a): Lube et al. 2004, h_f/r_i = 0.88 a^(1/6), capped at the
    initial height a (the short columns keep it): min(a, 0.88 a^(1/6))
    (docs/references.md).
"""

import math
from dataclasses import dataclass, field

import numpy as np

from collapse.output import RunFile

DEFAULT_SETTLE_FRACTION = 1e-4   # case schema default of [run] settle_ke_fraction
PE_SETTLE_FRACTION = 0.01        # potential-energy fallback of t_f
COLUMN_FACTOR = 2.0              # column side c = COLUMN_FACTOR * s
RING_FACTOR = 0.5                # ring width = RING_FACTOR * c
MIN_COUNT = 2                    # particles a column needs to count as deposit
TOP_RANK = 2                     # H = TOP_RANK-th highest top of a column
MAX_COLUMNS = 2000               # particles beyond 2000 columns from the axis are ignored
BOUNDARY_FIELDS = ("boundary", "is_boundary", "wall")  # optional flags of wall particles
MASS_RUNOUT_FRACTION = 0.99      # r_99: radius holding this fraction of the mass
KEEPS_HEIGHT_TOLERANCE = 0.03    # "keeps its height": h_f / h_0 >= 1 - this


# ====================================================================== case
def case_geometry(case, solver):
    """r_i, h_i, a, particle size s and g from a resolved case dict."""
    geo = case.get("geometry", {})
    r_i = float(geo["r_i"])
    if "h_i" in geo:
        h_i = float(geo["h_i"])
    else:
        h_i = float(geo["aspect_ratio"]) * r_i
    a = float(geo.get("aspect_ratio", h_i / r_i))
    solver = solver.lower()
    if solver == "dem":
        size = float(case.get("dem", {})["d_p"])
    elif solver == "sph":
        size = float(case.get("sph", {})["dx"])
    else:
        raise ValueError(f"unknown solver {solver!r}")
    run = case.get("run", {})
    return {
        "r_i": r_i, "h_i": h_i, "a": a, "size": size,
        "runout_threshold": runout_threshold(case, size),
        "g": float(case.get("gravity", 9.81)),
        "settle_fraction": float(run.get("settle_ke_fraction", DEFAULT_SETTLE_FRACTION)),
        "settle_min_time": float(run.get("settle_min_time", 0.0)),
    }


def runout_threshold(case, fallback=math.nan):
    """t_r = max(dem.d_p, sph.dx) of a resolved case, in metres: the deposit
    thickness below which neither solver's particles make a layer. Both
    solvers' run files of one case carry both sizes, so both are measured
    with the same length. `fallback` when the case gives neither."""
    sizes = []
    for sec, key in (("dem", "d_p"), ("sph", "dx")):
        v = case.get(sec, {}).get(key)
        if v is not None and float(v) > 0:
            sizes.append(float(v))
    return max(sizes) if sizes else float(fallback)


def reference_angles(case, derived=None):
    """[(label, theta_deg)]: the repose angles the reference curves are drawn
    at, from the case's own materials: the DEM grain friction angle, the SPH
    friction angle, and the 3-D Mohr-Coulomb angles that the SPH
    Drucker-Prager cone meets on the compression and extension meridians
    (mohr_coulomb_angles of derived sph.alpha_phi, when the case carries it)."""
    out = []
    dem, sph = case.get("dem", {}), case.get("sph", {})
    if "friction_angle" in dem:
        out.append(("DEM grain friction", float(dem["friction_angle"])))
    if "friction_angle" in sph:
        out.append(("SPH friction angle", float(sph["friction_angle"])))
    alpha = (derived or {}).get("sph", {}).get("alpha_phi")
    if alpha is not None and math.isfinite(float(alpha)) and float(alpha) > 0:
        phi_c, phi_e = mohr_coulomb_angles(float(alpha))
        out.append(("SPH DP, compression meridian", phi_c))
        out.append(("SPH DP, extension meridian", phi_e))
    return out


def mohr_coulomb_angles(alpha_phi):
    """(phi_c, phi_e) in degrees: the Mohr-Coulomb angles the SPH
    Drucker-Prager cone meets on the compression and extension meridians,
    from the case library's one definition (common/drucker_prager_matching.hpp,
    through collapse.case)."""
    from collapse.case import mohr_coulomb_angles as inverse  # the compiled case library
    return inverse(alpha_phi)


def mass_radius(x, y, mass, fraction=MASS_RUNOUT_FRACTION):
    """Radius from the axis within which `fraction` of the mass lies
    (particle centres, linear interpolation of the cumulative mass)."""
    r = np.hypot(np.asarray(x, np.float64), np.asarray(y, np.float64))
    m = np.broadcast_to(np.asarray(mass, np.float64), r.shape)
    ok = np.isfinite(r) & np.isfinite(m)
    r, m = r[ok], m[ok]
    if len(r) == 0 or m.sum() <= 0:
        return math.nan
    o = np.argsort(r)
    c = np.cumsum(m[o]) / m.sum()
    return float(np.interp(fraction, c, r[o]))


def corner_radius(geo):
    """Where the corner height is read: r_i - s."""
    return geo["r_i"] - geo["size"]


def granular_mask(frame):
    """Boolean mask of granular particles (drops flagged wall particles)."""
    n = len(frame["position"])
    mask = np.ones(n, dtype=bool)
    for name in BOUNDARY_FIELDS:
        if name in frame and np.shape(frame[name])[:1] == (n,):
            mask &= ~(np.asarray(frame[name]).reshape(n, -1)[:, 0] != 0)
    return mask


def particle_tops(frame, solver, size):
    """(x, y, top) of the granular particles of a frame: top = z + radius (DEM)
    or z + dx/2 (SPH)."""
    pos = np.asarray(frame["position"], dtype=np.float64).reshape(-1, 3)
    mask = granular_mask(frame)
    pos = pos[mask]
    if solver == "dem" and "radius" in frame:
        off = np.asarray(frame["radius"], dtype=np.float64).reshape(-1)[mask]
    else:
        off = 0.5 * size
    return pos[:, 0], pos[:, 1], pos[:, 2] + off


# =================================================================== surface
@dataclass
class SurfaceProfile:
    """Azimuthally averaged free surface: h[k] at ring radius r[k]."""
    r: np.ndarray
    h: np.ndarray
    size: float                 # particle size s
    column: float               # column side c
    columns: np.ndarray = field(repr=False, default=None)  # H on the column grid
    axis: float = math.nan      # H of the column on the axis

    def at(self, radius):
        """h at `radius` by linear interpolation (0 beyond the last ring)."""
        if len(self.r) == 0:
            return math.nan
        return float(np.interp(radius, self.r, self.h, right=0.0))

    @property
    def centre(self):
        """h_f: the surface height H of the column on the axis."""
        return float(self.axis)

    def runout(self, threshold=None):
        """r_f: outermost radius where h(r) falls below `threshold` (default s;
        run_metrics passes the case's runout threshold)."""
        thr = self.size if threshold is None else threshold
        above = np.nonzero(self.h >= thr)[0]
        if len(above) == 0:
            return math.nan
        k = above[-1]
        if k + 1 >= len(self.r):
            return float(self.r[k])
        r0, r1, h0, h1 = self.r[k], self.r[k + 1], self.h[k], self.h[k + 1]
        return float(r0 + (h0 - thr) / (h0 - h1) * (r1 - r0))


def surface_profile(x, y, top, size, column_factor=COLUMN_FACTOR,
                    ring_factor=RING_FACTOR, min_count=MIN_COUNT, rank=TOP_RANK,
                    locate="particle"):
    """Free-surface profile h(r) of a deposit from particle tops (see module doc).

    x, y, top: 1-D arrays (top = height of each particle's top); size: s.
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    top = np.asarray(top, dtype=np.float64)
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(top)
    x, y, top = x[ok], y[ok], top[ok]
    c = column_factor * size
    if len(x) == 0:
        return SurfaceProfile(np.zeros(0), np.zeros(0), size, c, np.zeros((0, 0)))
    # particles flung far away are strays; keep the grid bounded
    far = (np.abs(x) > MAX_COLUMNS * c) | (np.abs(y) > MAX_COLUMNS * c)
    if far.any():
        x, y, top = x[~far], y[~far], top[~far]
        if len(x) == 0:
            return SurfaceProfile(np.zeros(0), np.zeros(0), size, c, np.zeros((0, 0)))
    # column k spans [(k - 1/2) c, (k + 1/2) c): ties go up, so a lattice
    # whose points fall on column edges (to round-off) still puts the same
    # number in each
    ix = np.floor(x / c + (0.5 + 1e-6)).astype(np.int64)
    iy = np.floor(y / c + (0.5 + 1e-6)).astype(np.int64)
    m = int(max(np.abs(ix).max(), np.abs(iy).max())) + 2
    w = 2 * m + 1
    cell = (ix + m) * w + (iy + m)
    counts = np.bincount(cell, minlength=w * w)
    # rank-th highest top per column: sort by column, then by top descending.
    order = np.lexsort((-top, cell))
    cs = cell[order]
    starts = np.searchsorted(cs, np.arange(w * w), side="left")
    H = np.zeros(w * w)
    k = max(1, int(rank))
    filled = counts >= max(int(min_count), k)
    H[filled] = top[order][starts[filled] + k - 1]
    H = np.maximum(H, 0.0).reshape(w, w)
    # rings over every column centre within the grid's inscribed circle
    gi = (np.arange(w) - m) * c
    dist = np.hypot(gi[:, None], gi[None, :])
    inside = dist <= (m - 0.5) * c
    if locate == "particle":
        rp = np.hypot(x, y)[order][starts[filled] + k - 1]
        dist = dist.ravel().copy()
        dist[filled] = rp
        dist = dist.reshape(w, w)
    ring_w = ring_factor * c
    ring = np.floor(dist[inside] / ring_w + 0.5).astype(np.int64)
    nring = ring.max() + 1
    n_in = np.bincount(ring, minlength=nring)
    sum_h = np.bincount(ring, weights=H[inside], minlength=nring)
    sum_r = np.bincount(ring, weights=dist[inside], minlength=nring)
    has = n_in > 0
    r = sum_r[has] / n_in[has]
    h = sum_h[has] / n_in[has]
    return SurfaceProfile(r, h, size, c, H, float(H[m, m]))


def frame_profile(frame, solver, size, **kw):
    x, y, top = particle_tops(frame, solver, size)
    return surface_profile(x, y, top, size, **kw)


# ==================================================================== energy
def potential_energy(z, mass, g=9.81):
    """E_p = sum m g z (z of the particle centres above the base)."""
    z = np.asarray(z, dtype=np.float64)
    return float(np.sum(np.broadcast_to(mass, z.shape) * g * z))


def energy_loss_fraction(E_pi, E_pf):
    """dE/E_pi = (E_pi - E_pf) / E_pi (NaN when E_pi is not positive)."""
    if not (E_pi > 0):
        return math.nan
    return (E_pi - E_pf) / E_pi


def particle_masses(frame, solver, case):
    """Masses from a frame (fallback when the solver has no potential_energy)."""
    n = len(frame["position"])
    if solver == "dem":
        dem = case.get("dem", {})
        rho = float(dem.get("density", 2650.0)) * float(dem.get("density_scale", 1.0))
        if "radius" in frame:
            r = np.asarray(frame["radius"], dtype=np.float64).reshape(-1)
        else:
            r = np.full(n, 0.5 * float(dem["d_p"]))
        return rho * 4.0 / 3.0 * math.pi * r ** 3
    sph = case.get("sph", {})
    if "mass" in frame:
        return np.asarray(frame["mass"], dtype=np.float64).reshape(-1)
    return np.full(n, float(sph.get("density", 1540.0)) * float(sph["dx"]) ** 3)


def friction_share(series):
    """E_f/E_d per output, E_d = friction + damping + rotational resistance."""
    ef = np.asarray(series.get("dissipated_friction", []), dtype=np.float64)
    ed = ef + np.asarray(series.get("dissipated_damping", np.zeros_like(ef))) \
        + np.asarray(series.get("dissipated_rotational_resistance", np.zeros_like(ef)))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ed > 0, ef / np.where(ed > 0, ed, 1.0), np.nan)


def settling_time(series, E_pi, fraction=DEFAULT_SETTLE_FRACTION, min_time=0.0,
                  t_f_attr=math.nan):
    """(t_f, method): see the module doc. method is 'attribute',
    'kinetic_energy', 'potential_energy' or 'not_settled' (t_f = last time)."""
    if t_f_attr is not None and np.isfinite(t_f_attr) and t_f_attr > 0:
        return float(t_f_attr), "attribute"
    t = np.asarray(series.get("time", []), dtype=np.float64)
    if len(t) == 0:
        return math.nan, "not_settled"
    ke = np.asarray(series.get("kinetic_energy", np.zeros_like(t)), dtype=np.float64) \
        + np.asarray(series.get("rotational_energy", np.zeros_like(t)), dtype=np.float64)
    if np.isfinite(E_pi) and E_pi > 0:
        above = np.nonzero((ke >= fraction * E_pi) & (t >= min_time))[0]
        if len(above):
            k = above[-1]
            if k + 1 < len(t):
                return float(t[k + 1]), "kinetic_energy"
            return float(t[-1]), "not_settled"
    pe = series.get("potential_energy")
    if pe is not None and len(pe) > 1:
        pe = np.asarray(pe, dtype=np.float64)
        drop = pe[0] - pe[-1]
        if drop > 0:
            k = np.nonzero((pe - pe[-1]) <= PE_SETTLE_FRACTION * drop)[0]
            return float(t[k[0]]), "potential_energy"
    return float(t[-1]), "not_settled"


# ================================================================ references
def geometric_deposit(a, theta_deg, r_i=1.0):
    """Volume-conserving deposit at repose angle theta (see module doc).

    Returns dict shape ('truncated_cone' | 'cone'), r_f, h_f, r_top (in units
    of r_i when r_i = 1), hf_over_hi, dE_over_Epi (centroid z_c against h_i/2).
    """
    t = math.tan(math.radians(theta_deg))
    h_i = a * r_i
    if a <= math.sqrt(3.0) * t:
        h = h_i
        b = h / t                       # horizontal extent of the slope
        R = 0.5 * b + math.sqrt(r_i ** 2 - b * b / 12.0)
        rt = R - b
        z_c = h * (R * R + 2 * R * rt + 3 * rt * rt) / (4 * (R * R + R * rt + rt * rt))
        shape = "truncated_cone"
    else:
        R = (3.0 * r_i ** 2 * h_i / t) ** (1.0 / 3.0)
        h = R * t
        rt = 0.0
        z_c = h / 4.0
        shape = "cone"
    return {"shape": shape, "r_f": R, "h_f": h, "r_top": rt, "z_c": z_c,
            "hf_over_hi": h / h_i, "dE_over_Epi": 1.0 - z_c / (0.5 * h_i)}


def geometric_surface(r, a, theta_deg, r_i=1.0):
    """Surface height of geometric_deposit at radii r."""
    d = geometric_deposit(a, theta_deg, r_i)
    t = math.tan(math.radians(theta_deg))
    r = np.asarray(r, dtype=np.float64)
    return np.clip(np.minimum(d["h_f"], (d["r_f"] - r) * t), 0.0, None)


def lube_runout(a):
    """r_f / r_i of Lube et al. 2004 (dynamic axisymmetric collapse)."""
    a = np.asarray(a, dtype=np.float64)
    return 1.0 + np.where(a < 1.7, 1.24 * a, 1.6 * np.sqrt(a))


def lube_height(a):
    """h_f / r_i of Lube et al. 2004 (dynamic axisymmetric collapse):
    0.88 a^(1/6) for tall columns, the initial height h_f/r_i = a for short
    ones, here min(a, 0.88 a^(1/6)) (docs/references.md). The branches meet
    at a = 0.88^(6/5) = 0.858; the paper's own switch is quoted near a = 0.74,
    where 0.88 a^(1/6) would be 13 % above the initial column, so the fit is
    capped at the initial height rather than switched there."""
    a = np.asarray(a, dtype=np.float64)
    return np.minimum(a, 0.88 * a ** (1.0 / 6.0))


# =============================================================== run metrics
def _potential_energies(rf, solver, geo):
    """E_pi, E_pf: the first and last of the potential-energy series, else
    from the first and last frames."""
    s = rf.series
    if rf.has_series("potential_energy") and len(s.get("potential_energy", [])) > 0:
        return float(s["potential_energy"][0]), float(s["potential_energy"][-1])
    if rf.frames:
        f0, f1 = rf.frame(0), rf.frame(-1)
        m0 = particle_masses(f0, solver, rf.case)
        m1 = particle_masses(f1, solver, rf.case)
        return (potential_energy(np.asarray(f0["position"])[:, 2], m0, geo["g"]),
                potential_energy(np.asarray(f1["position"])[:, 2], m1, geo["g"]))
    return math.nan, math.nan


def _final_deposit(rf, solver, geo, out):
    """h_f, h_corner, r_f, r_99 of the last frame and h_0 of the first into
    out; the last frame's SurfaceProfile."""
    last = rf.frame(-1)
    prof = frame_profile(last, solver, geo["size"])
    out["h_f"] = prof.centre
    out["h_corner"] = prof.at(corner_radius(geo))
    out["r_f"] = prof.runout(geo["runout_threshold"])
    keep = granular_mask(last)
    pos = np.asarray(last["position"], dtype=np.float64).reshape(-1, 3)[keep]
    mass = particle_masses(last, solver, rf.case)
    mass = mass[keep] if np.ndim(mass) else mass
    out["r_99"] = mass_radius(pos[:, 0], pos[:, 1], mass)
    # the initial column measured the same way: how far the surface
    # convention (sphere tops, dx/2) puts h(0) from the nominal h_i
    out["h_0"] = frame_profile(rf.frame(0), solver, geo["size"]).centre
    return prof


def _histories(rf, solver, geo, t_f, out):
    """The height history per frame and the friction share per output, in t and t_n = t / t_f."""
    s = rf.series
    tn_scale = t_f if (np.isfinite(t_f) and t_f > 0) else math.nan
    ht, hc, hk = [], [], []
    for info in rf.frames:
        p = frame_profile(rf.frame(info), solver, geo["size"])
        ht.append(info.time)
        hc.append(p.centre / geo["h_i"])
        hk.append(p.at(corner_radius(geo)) / geo["h_i"])
    ht = np.array(ht)
    out["history"] = {"t": ht, "t_n": ht / tn_scale, "h_center_over_hi": np.array(hc),
                      "h_corner_over_hi": np.array(hk)}
    t = s.get("time", np.zeros(0))
    share = friction_share(s) if rf.has_series("dissipated_friction") and len(t) else np.full(len(t), np.nan)
    out["share"] = {"t": t, "t_n": t / tn_scale, "Ef_over_Ed": share}


def run_metrics(run, with_history=True, threshold=None):
    """Every metric of one run file (path or RunFile) as a dict.

    threshold: the runout threshold t_r in metres (default the case's,
    runout_threshold); a resolution ladder holds one for all its rungs.

    Keys: solver, case_name, status, a, r_i, h_i, size, h_0, h0_over_hi, h_f, hf_over_hi,
    hf_over_h0, hf_over_ri, h_corner, r_f, rf_over_ri, runout_threshold, r_99,
    r99_over_ri, reference_angles, t_f, t_f_method, E_pi, E_pf,
    dE_over_Epi, wall_clock_seconds, steps, particles, and (with_history)
    history = dict(t, t_n, h_center_over_hi, h_corner_over_hi) per frame,
    share = dict(t, t_n, Ef_over_Ed) per output (NaN when not computed),
    profile_final (SurfaceProfile of the last frame).
    """
    own = not isinstance(run, RunFile)
    rf = RunFile(run) if own else run
    try:
        solver = rf.solver
        geo = case_geometry(rf.case, solver)
        if threshold is not None:
            geo["runout_threshold"] = float(threshold)
        out = {
            "solver": solver, "case_name": rf.case_name, "status": rf.status,
            "path": rf.path, "a": geo["a"], "r_i": geo["r_i"], "h_i": geo["h_i"],
            "size": geo["size"],
            "wall_clock_seconds": rf.attr_float("wall_clock_seconds"),
            "steps": rf.attr_float("steps"), "particles": rf.attr_float("particles"),
            "settled": rf.attr_float("settled"),
        }
        s = rf.series
        frames = rf.frames
        E_pi, E_pf = _potential_energies(rf, solver, geo)
        out["E_pi"], out["E_pf"] = E_pi, E_pf
        out["dE_over_Epi"] = energy_loss_fraction(E_pi, E_pf)
        t_f, method = settling_time(s, E_pi, geo["settle_fraction"], geo["settle_min_time"],
                                    rf.attr_float("t_f"))
        if method == "attribute" and out["settled"] == 0:
            method = "attribute (not settled)"
        if not (np.isfinite(t_f) and t_f > 0) and frames:
            t_f, method = frames[-1].time, "not_settled"
        out["t_f"], out["t_f_method"] = t_f, method
        prof = _final_deposit(rf, solver, geo, out) if frames else None
        if prof is None:
            out["h_f"] = out["h_corner"] = out["r_f"] = out["h_0"] = out["r_99"] = math.nan
        out["runout_threshold"] = geo["runout_threshold"]
        out["reference_angles"] = reference_angles(rf.case, rf.derived)
        out["profile_final"] = prof
        out["hf_over_hi"] = out["h_f"] / geo["h_i"]
        out["h0_over_hi"] = out["h_0"] / geo["h_i"]
        out["hf_over_h0"] = out["h_f"] / out["h_0"] if out["h_0"] > 0 else math.nan
        out["r99_over_ri"] = out["r_99"] / geo["r_i"]
        out["hf_over_ri"] = out["h_f"] / geo["r_i"]
        out["rf_over_ri"] = out["r_f"] / geo["r_i"]
        out["hcorner_over_hi"] = out["h_corner"] / geo["h_i"]
        # the friction share of the dissipation at the end of the run
        share_f = friction_share(s) if rf.has_series("dissipated_friction") else np.zeros(0)
        out["Ef_over_Ed"] = float(share_f[-1]) if len(share_f) else math.nan
        if with_history:
            _histories(rf, solver, geo, t_f, out)
        return out
    finally:
        if own:
            rf.close()
