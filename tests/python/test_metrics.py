# SPDX-License-Identifier: GPL-2.0-or-later
"""Deposit and energy metrics on synthetic deposits with closed-form answers.

Bodies: the volume-conserving repose deposits of collapse.metrics
(geometric_deposit), a cone (a = 2, theta = 30 deg) and a truncated cone
(a = 0.55, theta = 30 deg), each filled with particles in two ways:

* SPH-like: a cubic lattice of spacing dx, cell centres inside the body,
  top of a particle = z + dx/2;
* DEM-like: a randomly rotated, randomly shifted, jittered FCC packing of
  spheres of diameter d (nearest-neighbour distance 1.1 d, solid fraction
  0.56, no overlaps), sphere centres inside the body, top = z + d/2.

Expected values: h_f = the body's height at the axis, r_f = the radius where
the body is one particle size thick (r_f,body - s / tan theta: thickness
below one particle size is not deposit), dE/E_pi = 1 - z_c / (h_i / 2) of the
closed form. Particle sizes are 1/100 of h_i (cone) and 1/40 of h_i
(truncated cone, whose height is smaller); at that resolution the discrete
answers are within 1 %.
"""

import math
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
if SCRIPTS not in sys.path:
    sys.path.insert(0, os.path.abspath(SCRIPTS))

from collapse import metrics as M  # noqa: E402

THETA = 30.0
TAN = math.tan(math.radians(THETA))


# ------------------------------------------------------------ generators
def lattice_fill(surface, rmax, hmax, dx):
    """SPH-like: lattice cell centres (i+1/2) dx inside z < surface(rho)."""
    n = int(math.ceil(rmax / dx)) + 1
    g = (np.arange(-n, n) + 0.5) * dx
    X, Y = np.meshgrid(g, g, indexing="ij")
    X, Y = X.ravel(), Y.ravel()
    rho = np.hypot(X, Y)
    keep = rho < rmax
    X, Y, hs = X[keep], Y[keep], surface(rho[keep])
    layers = []
    for z in (np.arange(int(math.ceil(hmax / dx)) + 1) + 0.5) * dx:
        m = z < hs
        if not m.any():
            break
        layers.append(np.column_stack([X[m], Y[m], np.full(m.sum(), z)]))
    return np.vstack(layers)


def _rotation(rng):
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def packing_fill(surface, rmax, hmax, d, rng, nn=1.1, jitter=0.05):
    """DEM-like: jittered FCC spheres of diameter d, random orientation and
    shift, centres with 0 <= z <= surface(rho). Jitter <= (nn - 1) d / 2 keeps
    the spheres apart."""
    A = nn * d * math.sqrt(2.0)                  # cubic cell edge of the FCC
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * A
    R = _rotation(rng)
    centre = np.array([0.0, 0.0, 0.5 * hmax])
    off = rng.uniform(0.0, A, 3)
    # lattice-index bounds of the box [-rmax, rmax]^2 x [0, hmax]
    corners = np.array([[sx * rmax, sy * rmax, z] for sx in (-1, 1) for sy in (-1, 1)
                        for z in (0.0, hmax)]) - centre
    lat = corners @ R                            # R^T applied to each corner
    lo = np.floor(lat.min(axis=0) / A).astype(int) - 1
    hi = np.ceil(lat.max(axis=0) / A).astype(int) + 1
    I, J = np.meshgrid(np.arange(lo[0], hi[0] + 1), np.arange(lo[1], hi[1] + 1), indexing="ij")
    I, J = I.ravel(), J.ravel()
    out = []
    margin = A * math.sqrt(3.0)
    for k in range(lo[2], hi[2] + 1):
        cells = np.column_stack([I, J, np.full(I.size, k)]) * A + off
        W = cells @ R.T + centre                 # cell origins, world frame
        near = (W[:, 2] >= -margin) & (W[:, 2] <= hmax + margin) & \
            (np.abs(W[:, 0]) <= rmax + margin) & (np.abs(W[:, 1]) <= rmax + margin)
        if not near.any():
            continue
        P = (cells[near][:, None, :] + basis[None, :, :]).reshape(-1, 3) @ R.T + centre
        m = (P[:, 2] >= 0) & (P[:, 2] <= hmax) & (np.abs(P[:, 0]) <= rmax) & (np.abs(P[:, 1]) <= rmax)
        P = P[m]
        P = P[P[:, 2] <= surface(np.hypot(P[:, 0], P[:, 1]))]
        out.append(P)
    P = np.vstack(out)
    v = rng.normal(size=P.shape)
    v /= np.linalg.norm(v, axis=1)[:, None]
    return P + v * rng.uniform(0.0, jitter * d, (len(P), 1))


def column_surface(a):
    return lambda rho: np.where(rho <= 1.0, a, 0.0)


def deposit_surface(a):
    return lambda rho: M.geometric_surface(rho, a, THETA)


CASES = {  # a: particle size (r_i = 1)
    2.0: 2.0 / 100,
    0.55: 0.55 / 40,
}


@pytest.fixture(scope="module")
def deposits():
    """(kind, a) -> dict(initial, final positions, size)."""
    rng = np.random.default_rng(20240605)
    out = {}
    for a, s in CASES.items():
        ref = M.geometric_deposit(a, THETA)
        for kind in ("sph", "dem"):
            if kind == "sph":
                fin = lattice_fill(deposit_surface(a), ref["r_f"] + 0.05, ref["h_f"] + s, s)
                ini = lattice_fill(column_surface(a), 1.05, a + s, s)
            else:
                fin = packing_fill(deposit_surface(a), ref["r_f"] + 0.05, ref["h_f"] + s, s, rng)
                ini = packing_fill(column_surface(a), 1.05, a + s, s, rng)
            out[kind, a] = {"initial": ini, "final": fin, "size": s, "ref": ref}
    return out


def _profile(P, s):
    return M.surface_profile(P[:, 0], P[:, 1], P[:, 2] + 0.5 * s, s)


# ------------------------------------------------------------ reference lines
TABLE = [  # the closed form of the geometric repose model (docs/metrics.md), to 3 decimals
    (24, 0.55, 1.552, 0.550, 0.385),
    (24, 1.0, 1.889, 0.841, 0.580),
    (24, 2.0, 2.380, 1.060, 0.735),
    (30, 0.55, 1.438, 0.550, 0.305),
    (30, 1.0, 1.732, 1.000, 0.500),
    (30, 2.0, 2.182, 1.260, 0.685),
]


@pytest.mark.parametrize("theta,a,rf,hf,dE", TABLE)
def test_geometric_model_reproduces_table(theta, a, rf, hf, dE):
    d = M.geometric_deposit(a, theta)
    assert round(d["r_f"], 3) == pytest.approx(rf, abs=1e-9)
    assert round(d["h_f"], 3) == pytest.approx(hf, abs=1e-9)
    assert round(d["dE_over_Epi"], 3) == pytest.approx(dE, abs=1e-9)


@pytest.mark.parametrize("theta", [24.0, 30.0, 35.0])
@pytest.mark.parametrize("a", [0.3, 0.55, 1.0, 1.2, 2.0, 3.0])
def test_geometric_model_conserves_volume_and_centroid(theta, a):
    """Integrate the model's surface numerically: volume pi r_i^2 h_i and the
    centroid implied by dE/E_pi."""
    d = M.geometric_deposit(a, theta)
    r = np.linspace(0.0, d["r_f"], 200001)
    h = M.geometric_surface(r, a, theta)
    vol = np.trapz(2 * np.pi * r * h, r)
    assert vol == pytest.approx(math.pi * a, rel=1e-6)
    zc = np.trapz(2 * np.pi * r * h * h / 2, r) / vol
    assert 1 - zc / (a / 2) == pytest.approx(d["dE_over_Epi"], rel=1e-5)
    expect = "truncated_cone" if a <= math.sqrt(3) * math.tan(math.radians(theta)) else "cone"
    assert d["shape"] == expect


def test_geometric_model_continuous_at_the_cone_limit():
    theta = 30.0
    a0 = math.sqrt(3) * math.tan(math.radians(theta))
    lo, hi = M.geometric_deposit(a0 - 1e-9, theta), M.geometric_deposit(a0 + 1e-9, theta)
    for k in ("r_f", "h_f", "dE_over_Epi"):
        assert lo[k] == pytest.approx(hi[k], rel=1e-6)
    assert lo["r_top"] == pytest.approx(0.0, abs=1e-4)


def test_lube_runout():
    assert M.lube_runout(1.0) == pytest.approx(2.24)
    assert M.lube_runout(0.55) == pytest.approx(1 + 1.24 * 0.55)
    assert M.lube_runout(4.0) == pytest.approx(1 + 1.6 * 2.0)
    assert M.lube_runout(1.7) == pytest.approx(1 + 1.6 * math.sqrt(1.7))


def test_lube_height():
    assert M.lube_height(0.55) == pytest.approx(0.55)          # short column: the initial height
    assert M.lube_height(2.0) == pytest.approx(0.88 * 2.0 ** (1 / 6))
    assert M.lube_height(0.8) == pytest.approx(0.8)            # capped: 0.88 a^(1/6) > a below 0.858
    assert M.lube_height(0.88 ** 1.2) == pytest.approx(0.88 ** 1.2)


# ------------------------------------------------------------ deposits
@pytest.mark.parametrize("kind", ["sph", "dem"])
@pytest.mark.parametrize("a", list(CASES))
def test_deposit_metrics_within_one_percent(deposits, kind, a):
    dep = deposits[kind, a]
    s, ref, fin, ini = dep["size"], dep["ref"], dep["final"], dep["initial"]
    prof = _profile(fin, s)
    assert prof.centre == pytest.approx(ref["h_f"], rel=0.01)
    rf_expected = ref["r_f"] - s / TAN        # thickness falls to one particle size
    assert prof.runout() == pytest.approx(rf_expected, rel=0.01)
    # not the body's outer edge: the particle-size threshold matters here
    assert abs(prof.runout() - ref["r_f"]) > 0.5 * s / TAN
    # same total mass M represented by each set of particles
    E_pi = M.potential_energy(ini[:, 2], 1.0 / len(ini))
    E_pf = M.potential_energy(fin[:, 2], 1.0 / len(fin))
    assert M.energy_loss_fraction(E_pi, E_pf) == pytest.approx(ref["dE_over_Epi"], rel=0.01)
    # the corner height follows the body's surface at r = r_i - s
    corner = float(M.geometric_surface(1.0 - s, a, THETA))
    assert prof.at(1.0 - s) == pytest.approx(corner, abs=0.5 * s)


@pytest.mark.parametrize("kind", ["sph", "dem"])
def test_initial_column_profile(deposits, kind):
    dep = deposits[kind, 0.55]
    s = dep["size"]
    prof = _profile(dep["initial"], s)
    assert prof.centre == pytest.approx(0.55, rel=0.01)
    # a vertical edge falls between two rings (c/2 = s apart), and the
    # spheres of the DEM-like column reach s/2 beyond r = 1
    assert prof.runout() == pytest.approx(1.0, abs=2.0 * s)
    inner = prof.r < 0.8
    assert np.all(np.abs(prof.h[inner] - 0.55) < s)
    # the corner, one particle size inside the initial wall, is at full height
    assert prof.at(M.corner_radius({"r_i": 1.0, "size": s})) == pytest.approx(0.55, abs=s)


@pytest.mark.parametrize("kind", ["sph", "dem"])
def test_stray_particles_do_not_move_runout(deposits, kind):
    dep = deposits[kind, 2.0]
    s, fin = dep["size"], dep["final"]
    base = _profile(fin, s).runout()
    rng = np.random.default_rng(7)
    n = 40
    rr = rng.uniform(base + 5 * s, 2 * base, n)
    ph = rng.uniform(0, 2 * np.pi, n)
    strays = np.column_stack([rr * np.cos(ph), rr * np.sin(ph), np.full(n, 0.5 * s)])
    # a small clump of three touching particles as well
    clump = np.array([[base + 10 * s + i * s, 0.0, 0.5 * s] for i in range(3)])
    prof = _profile(np.vstack([fin, strays, clump]), s)
    assert prof.runout() == pytest.approx(base, abs=0.05 * s)
    # whereas a closed ring of material one particle thick does extend it
    ring_r = base + 2 * s
    phi = np.arange(0, 2 * np.pi, 0.4 * s / ring_r)
    ring = np.concatenate([
        np.column_stack([(ring_r + dr) * np.cos(phi), (ring_r + dr) * np.sin(phi),
                         np.full(len(phi), z)])
        for dr in (-0.5 * s, 0.0, 0.5 * s) for z in (0.5 * s, 1.5 * s)])
    assert _profile(np.vstack([fin, ring]), s).runout() > base + s


def test_perched_particle_does_not_raise_centre(deposits):
    dep = deposits["sph", 0.55]
    s, fin = dep["size"], dep["final"]
    base = _profile(fin, s).centre
    perched = np.array([[0.0, 0.0, 0.55 + 0.5 * s]])
    assert _profile(np.vstack([fin, perched]), s).centre == pytest.approx(base, abs=1e-12)


def test_empty_deposit_gives_nan():
    prof = M.surface_profile([], [], [], 0.01)
    assert math.isnan(prof.runout()) and math.isnan(prof.centre)


# ------------------------------------------------------------ time, energy
def _series(t, ke, pe):
    return {"time": t, "kinetic_energy": ke, "rotational_energy": np.zeros_like(t),
            "potential_energy": pe}


def test_settling_time_from_kinetic_energy():
    t = np.linspace(0, 1, 101)
    ke = np.where((t > 0.1) & (t < 0.62), 1e-2, 1e-7)
    pe = 1.0 - 0.3 * np.clip(t / 0.6, 0, 1)
    tf, how = M.settling_time(_series(t, ke, pe), E_pi=1.0, fraction=1e-4)
    assert how == "kinetic_energy"
    assert tf == pytest.approx(0.62, abs=0.011)


def test_settling_time_attribute_wins_and_fallbacks():
    t = np.linspace(0, 1, 101)
    pe = 1.0 - 0.3 * np.clip(t / 0.5, 0, 1)
    s = _series(t, np.zeros_like(t), pe)
    assert M.settling_time(s, 1.0, t_f_attr=0.33) == (0.33, "attribute")
    tf, how = M.settling_time(s, 1.0)          # KE never above the threshold
    assert how == "potential_energy"
    assert tf == pytest.approx(0.5 * 0.99, abs=0.011)
    ke = np.full_like(t, 1.0)                  # still moving at the end
    assert M.settling_time(_series(t, ke, pe), 1.0) == (1.0, "not_settled")


def test_friction_share():
    s = {"dissipated_friction": np.array([0.0, 1.0, 3.0]),
         "dissipated_damping": np.array([0.0, 1.0, 0.5]),
         "dissipated_rotational_resistance": np.array([0.0, 0.0, 0.5])}
    share = M.friction_share(s)
    assert math.isnan(share[0])
    assert share[1:] == pytest.approx([0.5, 0.75])


def test_energy_loss_fraction():
    assert M.energy_loss_fraction(2.0, 0.5) == pytest.approx(0.75)
    assert math.isnan(M.energy_loss_fraction(0.0, 0.0))


def test_lattice_on_column_edges_gives_uniform_columns():
    """A lattice with points at i dx (on the column edges of c = 2 dx) still
    gives a flat surface everywhere inside the column, edge rings included."""
    dx = 0.05
    g = np.arange(-20, 21) * dx
    X, Y, Z = np.meshgrid(g, g, (np.arange(10) + 0.5) * dx, indexing="ij")
    keep = np.hypot(X, Y) <= 1.0 + 1e-9
    prof = M.surface_profile(X[keep], Y[keep], Z[keep] + dx / 2, dx)
    inner = prof.r < 1.0 - 2 * dx
    assert np.allclose(prof.h[inner], 0.5)
    assert prof.runout() == pytest.approx(1.0, abs=2 * dx)


# ------------------------------------------------------------ one runout for both
@pytest.mark.parametrize("a", [0.55, 2.0])
def test_same_deposit_same_runout_dem_and_sph_way(a):
    """One deposit (the geometric body at 30 deg) sampled DEM-like (spheres
    of d = r_i/35.5) and SPH-like (a lattice of dx = r_i/20: the seed's ratio
    of the two sizes at twice its resolution) gives the same r_f within 1 %
    with the common threshold t_r = max(d, dx), and the same r_99 within
    1 %. With each solver's own size as the threshold instead
    DEM runs out further by about (dx - d) / tan(theta), 3 % here. (At the
    seed's own r_i/dx = 10 the lattice sampling alone moves the SPH r_f by up
    to 3 % at a = 0.55: the lattice steps in dx on a slope of 30 deg.)"""
    rng = np.random.default_rng(11)
    d, dx = 1.0 / 35.5, 1.0 / 20.0
    case = {"dem": {"d_p": d}, "sph": {"dx": dx}}
    t_r = M.runout_threshold(case)
    assert t_r == dx
    ref = M.geometric_deposit(a, THETA)
    surf = deposit_surface(a)
    # several random DEM packings: the comparison must hold for each
    sph = lattice_fill(surf, ref["r_f"] + 0.1, ref["h_f"] + dx, dx)
    p_sph = _profile(sph, dx)
    r99_sph = M.mass_radius(sph[:, 0], sph[:, 1], 1.0)
    for _ in range(3):
        dem = packing_fill(surf, ref["r_f"] + 0.1, ref["h_f"] + d, d, rng)
        p_dem = _profile(dem, d)
        assert p_dem.runout(t_r) == pytest.approx(p_sph.runout(t_r), rel=0.01)
        r99_dem = M.mass_radius(dem[:, 0], dem[:, 1], 1.0)
        assert r99_dem == pytest.approx(r99_sph, rel=0.01)
        # each at its own size: DEM's runout is further out, by about
        # (dx - d) / tan(theta) -- the bias the common threshold removes
        own = p_dem.runout(d) - p_sph.runout(dx)
        assert own > 0.5 * (dx - d) / TAN


def test_runout_threshold_is_the_coarser_size():
    assert M.runout_threshold({"dem": {"d_p": 3.2e-4}, "sph": {"dx": 5.68e-4}}) == 5.68e-4
    assert M.runout_threshold({"dem": {"d_p": 9.5e-4}, "sph": {"dx": 8.1e-4}}) == 9.5e-4
    assert math.isnan(M.runout_threshold({}))


def test_mass_radius_of_a_uniform_disc():
    """Uniform disc of radius R: a fraction f of the mass lies within R sqrt(f)."""
    rng = np.random.default_rng(3)
    n = 400000
    r = np.sqrt(rng.uniform(0, 1, n))
    ph = rng.uniform(0, 2 * np.pi, n)
    assert M.mass_radius(r * np.cos(ph), r * np.sin(ph), 1.0) == pytest.approx(math.sqrt(0.99), rel=1e-3)
    assert M.mass_radius(r * np.cos(ph), r * np.sin(ph), 1.0, 0.25) == pytest.approx(0.5, rel=5e-3)


@pytest.mark.parametrize("phi", [20.0, 30.0, 40.0])
def test_mohr_coulomb_angles_invert_the_cone_matchings(phi):
    """A cone through the compression corners of the pyramid of angle phi
    (alpha = 2 sin phi / (sqrt 3 (3 - sin phi))) gives back phi_c = phi; one
    through its extension corners gives back phi_e = phi."""
    s = math.sin(math.radians(phi))
    a_c = 2 * s / (math.sqrt(3) * (3 - s))
    a_e = 2 * s / (math.sqrt(3) * (3 + s))
    assert M.mohr_coulomb_angles(a_c)[0] == pytest.approx(phi, abs=1e-9)
    assert M.mohr_coulomb_angles(a_e)[1] == pytest.approx(phi, abs=1e-9)
    # phi_c < phi_e for any cone
    assert M.mohr_coulomb_angles(a_c)[0] < M.mohr_coulomb_angles(a_c)[1]


def test_reference_angles_follow_the_case():
    """The references are the case's own angles, not the seed's 24 and 30."""
    t = math.tan(math.radians(35.0))
    alpha = t / math.sqrt(9 + 12 * t * t)       # plane strain, Bui et al. 2008
    case = {"dem": {"friction_angle": 19.0}, "sph": {"friction_angle": 35.0}}
    got = dict(M.reference_angles(case, {"sph": {"alpha_phi": alpha}}))
    assert got["DEM grain friction"] == 19.0
    assert got["SPH friction angle"] == 35.0
    assert got["SPH DP, compression meridian"] < 35.0 < got["SPH DP, extension meridian"] + 1.5
    # plane strain at 30 deg: 21.4 and 28.9 deg
    t = math.tan(math.radians(30.0))
    pc, pe = M.mohr_coulomb_angles(t / math.sqrt(9 + 12 * t * t))
    assert (round(pc, 1), round(pe, 1)) == (21.4, 28.9)


@pytest.mark.parametrize("phi", [20.0, 35.0])
def test_the_matching_and_its_inverse_are_the_case_librarys(phi):
    """Python reaches both directions of the Drucker-Prager matching through
    the case module (common/drucker_prager_matching.hpp, one definition): the
    solver's cone through the compression / extension corners gives back
    phi on that meridian, and a matching the library does not have is an
    error naming the key's choices."""
    from collapse import case as C
    a_c, k_c = C.drucker_prager_constants("compression_cone", phi, 1000.0)
    a_e, _ = C.drucker_prager_constants("extension_cone", phi, 1000.0)
    assert C.mohr_coulomb_angles(a_c)[0] == pytest.approx(phi, abs=1e-12)
    assert C.mohr_coulomb_angles(a_e)[1] == pytest.approx(phi, abs=1e-12)
    s = math.sin(math.radians(phi))
    assert k_c == pytest.approx(6 * 1000.0 * math.cos(math.radians(phi)) / (math.sqrt(3) * (3 - s)), rel=1e-15)
    with pytest.raises(ValueError, match="plane_strain, compression_cone, extension_cone"):
        C.drucker_prager_constants("triaxial", phi, 0.0)
