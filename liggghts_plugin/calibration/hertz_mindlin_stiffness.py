# SPDX-License-Identifier: GPL-2.0-or-later
"""The hybrid contact stiffness (Kermani et al. 2015): the linear kn, ks,
kn_wall, ks_wall of a column measured from a Hertz-Mindlin run of it.

The case's column (the project's packing) is run at rest under gravity with
stock LIGGGHTS Hertz-Mindlin contacts (``model hertz tangential history``,
pair and walls) and the grains' elastic constants (case keys
``dem.youngs_modulus``, ``dem.poisson``, ``dem.wall_youngs_modulus``), until
the kinetic energy has died away (method hertz_run; force_map maps the
linear packing's own contact forces through Hertz-Mindlin theory instead,
see force_map). Then every contact's secant stiffness is
measured from the engine's own forces and displacements:

- normal: k_n = F_n / delta_n (the overlap);
- tangential: k_t = |F_t| / |xi|, xi the tangential spring's displacement
  (the contact history).

Particle-particle contacts come from ``compute pair/gran/local``; the
cylinder and the base are separate primitive walls whose per-particle force
(``store_force``) and tangential history are read per particle, the overlap
from the geometry (a sphere touches each primitive at most once).

Aggregation (what the linear model gets): the force-weighted mean
``sum F_i k_i / sum F_i`` (F_n for k_n, |F_t| for k_t), so that the
contacts that carry the column's weight set the stiffness; beside it the
plain mean, the ratio of sums ``sum F / sum delta`` and the percentiles.

Two conventions (``dem.stiffness_convention``):

- ``contact``: the values above, the stiffness of the contact spring;
- ``pfc_ball``: PFC3D's ball and wall stiffnesses, which a contact puts in
  series: ball k_ball = 2 k_pp (two equal balls), wall
  ``k_wall = 1 / (1/k_pw - 1/k_ball)`` (undefined, None, when the measured
  wall contact is at least as stiff as a ball alone).
"""
from __future__ import annotations

import json
import math
import os
import re
import subprocess
import time
from pathlib import Path

import numpy as np

from collapse.case import build_dir, load_case

PERCENTILES = (5, 25, 50, 75, 95)


# ---------------------------------------------------------------- Hertz-Mindlin theory
def effective_modulus(E1, nu1, E2, nu2):
    """Hertz's E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)."""
    return 1.0 / ((1 - nu1 ** 2) / E1 + (1 - nu2 ** 2) / E2)


def effective_shear_modulus(E1, nu1, E2, nu2):
    """Mindlin's G* = 1 / ((2 - nu1)/G1 + (2 - nu2)/G2), G = E / (2 (1 + nu))."""
    G1, G2 = E1 / (2 * (1 + nu1)), E2 / (2 * (1 + nu2))
    return 1.0 / ((2 - nu1) / G1 + (2 - nu2) / G2)


def hertz_overlap(F, E_star, R_star):
    """The overlap of a Hertz contact under the normal force F: F = 4/3 E* sqrt(R*) delta^(3/2)."""
    return (3.0 * F / (4.0 * E_star * math.sqrt(R_star))) ** (2.0 / 3.0)


def hertz_secant(F, E_star, R_star):
    """Secant normal stiffness F/delta of a Hertz contact under F (the tangent one is 3/2 of it)."""
    return F / hertz_overlap(F, E_star, R_star)


def mindlin_stiffness(F, E_star, G_star, R_star):
    """Tangential stiffness 8 G* a (a = sqrt(R* delta) the contact radius) at the normal force F."""
    return 8.0 * G_star * math.sqrt(R_star * hertz_overlap(F, E_star, R_star))


def materials(case):
    """E*, G*, R*, m_eff of the particle-particle ('pp') and particle-wall ('pw') contacts."""
    d = case["dem"]
    E, nu, Ew = d["youngs_modulus"], d["poisson"], d["wall_youngs_modulus"]
    R, m = case["derived"]["dem"]["radius"], case["derived"]["dem"]["mass"]
    return {"pp": dict(E_star=effective_modulus(E, nu, E, nu), G_star=effective_shear_modulus(E, nu, E, nu),
                       R_star=R / 2, m_eff=m / 2),
            "pw": dict(E_star=effective_modulus(E, nu, Ew, nu), G_star=effective_shear_modulus(E, nu, Ew, nu),
                       R_star=R, m_eff=m)}


def reference_contacts(case):
    """(m_eff, tangent normal stiffness 3/2 F/delta) of the pair and wall contacts at a force ten
    times the column's base pressure on one grain's cross-section d_p^2 (far in the tail of the
    contact forces)."""
    d = case["derived"]["dem"]
    p_base = (1 - case["dem"]["porosity"]) * case["dem"]["density"] * case["dem"]["density_scale"] * \
        case["gravity"] * case["geometry"]["h_i"]
    F_ref = max(10 * p_base * case["dem"]["d_p"] ** 2, d["mass"] * case["gravity"])
    return {k: (c["m_eff"], 1.5 * hertz_secant(F_ref, c["E_star"], c["R_star"])) for k, c in materials(case).items()}


def column_frequency(case):
    """The column's lowest elastic mode, omega = (pi/2) c/h_i, the wave speed c = d_p sqrt(k/m)
    on the reference pair contacts (a chain of grains)."""
    m, k = reference_contacts(case)["pp"]
    return 0.5 * math.pi * case["dem"]["d_p"] / case["geometry"]["h_i"] * math.sqrt(k / (2 * m))


def viscous_damping(case, ratio=0.1):
    """A background damping coefficient (N s/m per grain), 2 ratio m omega: the fraction ratio of
    critical damping of the column's lowest mode (column_frequency), so that its vibration dies
    in a few tens of periods. Stronger damping makes the column creep to rest, slowly, at a
    kinetic energy that looks still, and holds back grains that fall back after the release of
    a softer packing's overlaps (terminal speed g / (2 ratio omega))."""
    return 2 * ratio * case["derived"]["dem"]["mass"] * column_frequency(case)


def hertz_step(case, dt_fraction):
    """The Hertz run's step: dt_fraction of the shortest contact duration pi sqrt(m_eff/k) of the
    reference contacts (reference_contacts)."""
    tc = min(math.pi * math.sqrt(m / k) for m, k in reference_contacts(case).values())
    return dt_fraction * tc


# ---------------------------------------------------------------- LIGGGHTS scripts
HEADER = """atom_style sphere
atom_modify map array
boundary m m m
newton off
communicate single vel yes
units si
"""

# per-contact columns of compute pair/gran/local: pos (6) id (3) force (3)
# force_normal (3) force_tangential (3) history (3: the tangential spring) delta (1)
PP_COLUMNS = 22


def restart_to_data(driver, restart, data, workdir):
    """A packing restart file -> a data file with one more atom type (the walls' material)."""
    script = Path(workdir) / "to_data.in"
    # a packing of an EPSD case carries the rolling spring's history slots
    # (its packing.key says so): the pair that reads it must have them too
    key = Path(restart).parent / "packing.key"
    rolling = "on" if key.exists() and "rolling_history=on" in key.read_text() else "off"
    script.write_text(HEADER + f"""read_restart {restart}
pair_style gran model lsd kn 1 kt 1 e 0.5 mu 0 rolling_history {rolling}
pair_coeff * *
write_data {data}.tmp
""")
    _run([driver, "-in", str(script), "-echo", "none", "-log", str(Path(workdir) / "to_data.log")], workdir)
    text = Path(f"{data}.tmp").read_text()
    text = re.sub(r"^(\s*)(\d+) atom types", lambda m: f"{m.group(1)}{int(m.group(2)) + 1} atom types", text,
                  count=1, flags=re.M)
    Path(data).write_text(text)
    os.remove(f"{data}.tmp")


def _atoms_section(lines):
    """(first, last) line indices of the data file's Atoms rows."""
    start = next(i for i, l in enumerate(lines) if l.split("#")[0].strip() == "Atoms") + 1
    while not lines[start].strip():
        start += 1
    end = start
    while end < len(lines) and lines[end].strip():
        end += 1
    return start, end


def _read_atoms(data):
    """The data file's lines, the Atoms rows' line range (a, b), the rows split, their diameters and
    positions (n, 3) (atom_style sphere: id type diameter density x y z ...)."""
    lines = Path(data).read_text().split("\n")
    a, b = _atoms_section(lines)
    rows = [l.split() for l in lines[a:b]]
    d = np.array([float(r[2]) for r in rows])
    x = np.array([[float(r[4]), float(r[5]), float(r[6])] for r in rows])
    return lines, (a, b), rows, d, x


def _overlaps(d, x, r_i):
    """Every overlap of spheres (diameters d, centres x) with each other, the base z = 0 and the
    cylinder r_i: the touching pairs' overlaps and mid-heights, and the per-sphere base and cylinder
    overlaps (positive where they touch)."""
    from scipy.spatial import cKDTree

    R = 0.5 * d
    pairs = cKDTree(x).query_pairs(2 * R.max() * (1 + 1e-9), output_type="ndarray").reshape(-1, 2)
    i, j = pairs[:, 0], pairs[:, 1]
    pp = R[i] + R[j] - np.linalg.norm(x[i] - x[j], axis=1)
    touch = pp > 0
    return dict(pp=pp[touch], pp_z=0.5 * (x[i, 2] + x[j, 2])[touch], base=R - x[:, 2],
                cylinder=R - (r_i - np.hypot(x[:, 0], x[:, 1])))


def relieve_overlaps(data, r_i):
    """Shrink every grain of a data file by the same amount, so that no grain overlaps another grain,
    the base z = 0 or the cylinder r_i; the mass is kept (density x (d/d')^3). Returns the diameter
    change (m, 0 when nothing overlaps) and the largest overlaps found.

    Why: a packing made with softened linear springs carries the column's weight on overlaps
    F/k_soft, 1000 times larger than Hertz's at Table 1 / 1000. Hertz contacts at those overlaps would
    push with thousands of grain weights and store several E_pi of elastic energy: the column would
    burst instead of relaxing. Shrunk by the largest overlap (0.013 d_p on the paper a = 0.55 column),
    the grains stand apart and settle onto Hertz overlaps under their own weight, from the same
    arrangement; slowly under the background damping (README)."""
    lines, (a, _b), rows, d, x = _read_atoms(data)
    ov = _overlaps(d, x, r_i)
    worst = {"particle_particle": float(max(0.0, ov["pp"].max(initial=0.0))),
             "base": float(max(0.0, ov["base"].max())), "cylinder": float(max(0.0, ov["cylinder"].max()))}
    # a pair overlap falls by the diameter change, a wall overlap by half of it
    shrink = max(worst["particle_particle"], 2 * worst["base"], 2 * worst["cylinder"])
    if shrink > 0:
        for i, r in enumerate(rows):
            dn = d[i] - shrink
            r[2] = repr(dn)
            r[3] = repr(float(r[3]) * (d[i] / dn) ** 3)
            lines[a + i] = " ".join(r)
        Path(data).write_text("\n".join(lines))
    return shrink, worst


def force_map(case, data):
    """The hybrid stiffness without a Hertz run: every contact of the case's own linear packing at rest
    (data: its data file) keeps its normal force F = k delta (kn_contact, kn_wall_contact of the case:
    the packing must have been made with them), and gets the Hertz secant stiffness F/delta_H(F) and
    Mindlin's tangential stiffness 8 G* sqrt(R* delta_H(F)) of the grain material under that force.
    The assumption: the force network of a static packing under its weight is set by the geometry and
    the weight, not by the contact law (exact for rigid grains). Returns contacts() -like arrays with
    delta = delta_H and the tangential pair (Ft, xi) = (F, F / k_t), so that secant_stiffnesses()
    aggregates k_t weighted by the normal force."""
    _lines, _ab, _rows, d, x = _read_atoms(data)
    dv = case["derived"]["dem"]
    mat = materials(case)
    ov = _overlaps(d, x, case["geometry"]["r_i"])
    cyl, base = ov["cylinder"] > 0, ov["base"] > 0
    sets = {"pp": (dv["kn_contact"], ov["pp"], ov["pp_z"], mat["pp"]),
            "pw": (dv["kn_wall_contact"], np.concatenate([ov["cylinder"][cyl], ov["base"][base]]),
                   np.concatenate([x[cyl, 2], x[base, 2]]), mat["pw"])}
    out = {}
    for kind, (k_lin, overlap, z, m) in sets.items():
        F = k_lin * overlap
        dH = hertz_overlap(F, m["E_star"], m["R_star"])
        kt = 8.0 * m["G_star"] * np.sqrt(m["R_star"] * dH)
        out[kind] = dict(Fn=F, delta=dH, Ft=F, xi=F / kt, z=z)
    out["pw_counts"] = {"cylinder": int(np.sum(cyl)), "base": int(np.sum(base))}
    return out


def data_types(data):
    m = re.search(r"^\s*(\d+) atom types", Path(data).read_text(), flags=re.M)
    return int(m.group(1))


def _relax_loop(tag, quiet, nmax, chunk, n_min):
    """LIGGGHTS lines that run in chunks until the variable `quiet` is true
    (after n_min chunks, at most nmax), then print the step reached."""
    return f"""variable n{tag} loop {nmax}
label relax{tag}
run {chunk}
if "${{n{tag}}} >= {n_min} && ${{{quiet}}}" then "jump SELF done{tag}"
next n{tag}
jump SELF relax{tag}
label done{tag}
variable st{tag} equal step
print "RELAXED {tag} steps ${{st{tag}}} ekin ${{ekin}}"
"""


def _rotational_resistance_fix(case):
    """The seed's viscous rotational resistance as the case sets it ("" when off)."""
    d, dv = case["dem"], case["derived"]["dem"]
    rr = d["rotational_resistance"]
    if rr == 1:
        return ""
    if d["rotational_resistance_dt_ref"] == "step":
        return f"fix rr all rotational/resistance {rr}"
    return f"fix rr all rotational/resistance {rr} dt_ref {dv['rotational_resistance_dt_ref']}"


def relax_chunks(dt, t_min, t_max, chunk, relieved):
    """The chunks of `chunk` steps that each phase of the Hertz run takes at least and at most
    ({phase: (n_min, n_max)}, in run order), as hertz_script loops them: every phase runs at least
    n_min chunks (t_min) and stops at the first chunk after that where the column is at rest; the
    fall (relieved packings only) at most half of t_max, the packing-friction phase a quarter, the
    case-friction phase t_max."""
    n_min, n_max = max(1, int(math.ceil(t_min / dt / chunk))), max(1, int(math.ceil(t_max / dt / chunk)))
    phases = {}
    if relieved:
        phases["fall"] = (n_min, max(n_min, n_max // 2))
    phases["packing"] = (n_min, max(n_min, n_max // 4))
    phases["frictional"] = (n_min, n_max)
    return phases


def hertz_script(case, data, dt, t_min, t_max, ke_fraction, chunk, workdir, relieved=False, mu_pack=0.0,
                 probe_steps=None):
    """The Hertz-Mindlin relaxation at rest, then the per-contact dumps (pp.txt, atoms.txt).
    relieved: the grains were shrunk (relieve_overlaps) and stand apart by up to the shrink; they
    first fall onto each other and the base without the background damping (under it they would
    sink at its terminal speed, g / (2 ratio omega) = 0.3 mm/s in the paper columns).
    mu_pack: the friction the packing was made with (its packing.json), which holds the packing's
    structure while the overlaps re-equilibrate; frictionless grains would compact a packing made
    with friction (a paper column, mu_pack = 0.13: 60 % of the weight still sinking after 5 ms).
    probe_steps: the same set-up, then only probe_steps steps of phase 1 and no dumps (the timed
    probe of estimate_hertz_run)."""
    d, dv = case["dem"], case["derived"]["dem"]
    ntypes = data_types(data)
    wall = ntypes  # the last type: the walls' material
    E = " ".join(str(d["youngs_modulus"] if t < wall else d["wall_youngs_modulus"]) for t in range(1, ntypes + 1))
    nu = " ".join(str(d["poisson"]) for _ in range(ntypes))

    def pairs(grain, walls):
        return " ".join(str(walls if (i == wall or j == wall) else grain)
                        for i in range(1, ntypes + 1) for j in range(1, ntypes + 1))

    E_pi = dv["potential_energy"]
    rotres = _rotational_resistance_fix(case)
    n_min, n_max = max(1, int(math.ceil(t_min / dt / chunk))), max(1, int(math.ceil(t_max / dt / chunk)))

    def relax(tag, quiet, nmax):
        return _relax_loop(tag, quiet, nmax, chunk, n_min)
    friction = f"fix m4 all property/global coefficientFriction peratomtypepair {ntypes} "
    # the fall ends when the column rests on the base (its force within 2 % of the weight) and the fall's
    # kinetic energy (about M g x the settling, a few 1e-2 E_pi) has died in the contacts to 1e-5 E_pi:
    # the base force alone is met for an instant when the bottom layer lands and the rest still falls
    fall = ("# 0: the shrunk grains fall together, undamped, until they rest on the base\n"
            f"variable landed equal (abs(c_fbase-v_weight)<0.02*v_weight)*(v_ekin<{1e-5 * E_pi})\n"
            + relax("fall", "landed", max(n_min, n_max // 2)) if relieved and probe_steps is None else "")
    setup = HEADER + f"""hard_particles yes
read_data {data}
neighbor {0.1 * d['d_p']} bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype {E}
fix m2 all property/global poissonsRatio peratomtype {nu}
fix m3 all property/global coefficientRestitution peratomtypepair {ntypes} {pairs(d['restitution'], d['wall_restitution'])}
{friction}{pairs(mu_pack, mu_pack)}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt}
fix cyl all wall/gran model hertz tangential history primitive type {wall} zcylinder {case['geometry']['r_i']} 0. 0. store_force yes
fix base all wall/gran model hertz tangential history primitive type {wall} zplane 0.0 store_force yes
fix grav all gravity {case['gravity']} vector 0 0 -1
fix integr all nve/sphere
{rotres}
compute cpp all pair/gran/local pos id force force_normal force_tangential history delta
compute rke all erotate/sphere
variable ekin equal ke+c_rke
compute fbase all reduce sum f_force_base[3]
compute fcyl all reduce sum f_force_cyl[3]
variable weight equal mass(all)*{case['gravity']}
# at rest: the kinetic energy below the threshold and the walls (base and
# cylinder) carrying the weight within 1e-3
variable quiet1 equal (v_ekin<{100 * ke_fraction * E_pi})*(abs(c_fbase+c_fcyl-v_weight)<1e-3*v_weight)
variable quiet equal (v_ekin<{ke_fraction * E_pi})*(abs(c_fbase+c_fcyl-v_weight)<1e-3*v_weight)
thermo_style custom step atoms ke c_rke c_fbase c_fcyl v_weight
thermo_modify lost error norm no
thermo {chunk}
# 1: the packing's own friction mu_pack = {mu_pack}, with a background
# viscous damping: the overlaps re-equilibrate under the weight in the
# packing's structure; the damping stays on in 2: it changes no state at
# rest, only how fast the column gets there
{fall}fix visc all viscous {viscous_damping(case)}
"""
    if probe_steps is not None:
        return setup + f"run {int(probe_steps)}\n"
    return setup + f"""{relax("packing", "quiet1", max(n_min, n_max // 4))}
# 2: the case's friction (pair, walls); the tangential springs load from here
{friction}{pairs(dv['mu'], case['derived']['wall']['mu'])}
{relax("frictional", "quiet", n_max)}
{_contact_dumps(workdir)}"""


# The columns of the grains' dump: position, radius, and each wall's force and history.
ATOM_COLUMNS = ("id x y z radius f_force_cyl[1] f_force_cyl[2] f_force_cyl[3] f_history_cyl[1] f_history_cyl[2] "
                "f_history_cyl[3] f_force_base[1] f_force_base[2] f_force_base[3] f_history_base[1] "
                "f_history_base[2] f_history_base[3]")


def _contact_dumps(workdir):
    """The end of the Hertz script: every contact (pp.txt) and every grain with its wall contacts
    (atoms.txt), at full precision, in one step."""
    cols = " ".join(f"c_cpp[{i}]" for i in range(1, PP_COLUMNS + 1))
    return f"""dump dpp all local 1 {workdir}/pp.txt {cols}
dump_modify dpp format "{' '.join(['%.17g'] * PP_COLUMNS)}"
dump dat all custom 1 {workdir}/atoms.txt {ATOM_COLUMNS}
dump_modify dat format "%d {' '.join(['%.17g'] * 16)}"
run 0
"""


def _run(cmd, cwd):
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if p.returncode != 0:
        raise RuntimeError(" ".join(map(str, cmd)) + f" failed (status {p.returncode}):\n" +
                           p.stdout[-3000:] + p.stderr[-3000:])
    return p


# ---------------------------------------------------------------- what the Hertz run costs
LOOP_TIME = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)


# The probe's first steps run faster than the rest of the run: on the medium a = 0.55 column
# (2026-12-21, 1 914 grains, 155 000 steps) the engine's rate per 500-step chunk fell from
# 13.5e6 grain-steps/s over the first chunks to 6.1e6 at the end at the same neighbour count (the
# contacts close again as the column resettles), 1.30 times the probe's 9.5e6 on average; the upper
# bound of the estimate allows for that with this margin (the lower bound, the fastest case, not).
RATE_MARGIN = 1.5


class CostLimitExceeded(RuntimeError):
    """The Hertz run's estimate is above the limit and the tool will not fall back to the force map
    (method hertz_run asked for, or a packing not known to be the case's); .estimate holds it."""

    def __init__(self, message, estimate):
        super().__init__(message)
        self.estimate = estimate


def estimate_hertz_run(driver, case, data, dt, t_min, t_max, ke_fraction, chunk, workdir, relieved, mu_pack,
                       probe_steps=200):
    """What the Hertz run will cost, before it starts.

    The run's length is not known in advance: each phase stops at the first chunk after t_min where the
    column is at rest, at the latest at its share of t_max (relax_chunks). Its bounds in steps, S_min and
    S_max, times the grains N are its work in grain-steps. The rate, grain-steps per second, is measured
    on this machine by a timed probe: the same script (same packing, contacts, walls, step) run for
    probe_steps steps of its first phase (200: a longer probe is no better, the steps after the first few
    hundred run up to twice as fast while the Hertz contacts push the column apart: on the medium
    a = 0.55 column a 1 568-step probe gave 1.7e7 grain-steps/s, the 200-step probe 7.8e6 and 9.5e6,
    the whole run 7.3e6); the rate is N probe_steps / (the engine's own "Loop time", the
    time stepping took, without reading the data and setting up), and the set-up (the rest of the
    probe's wall time) is counted once more. The times are then bounds too: at least
    `min_s` = set-up + S_min N / rate, at most `max_s` = set-up + RATE_MARGIN S_max N / rate (t_max
    reached; the margin for the rate falling after the probe's first steps, RATE_MARGIN). Measured
    against the runs: docs/results/stiffness.md."""
    probe_dir = Path(workdir) / "probe"
    probe_dir.mkdir(parents=True, exist_ok=True)
    script = probe_dir / "probe.in"
    script.write_text(hertz_script(case, data, dt, t_min, t_max, ke_fraction, chunk, probe_dir,
                                   relieved=relieved, mu_pack=mu_pack, probe_steps=probe_steps))
    t0 = time.time()
    p = _run([driver, "-in", str(script), "-echo", "none", "-log", str(probe_dir / "probe.log")], str(probe_dir))
    wall = time.time() - t0
    loops = [(float(m.group(1)), int(m.group(3)), int(m.group(4))) for m in LOOP_TIME.finditer(p.stdout)]
    if not loops or sum(l[1] for l in loops) == 0:
        raise RuntimeError(f"the Hertz probe ({script}) printed no loop time:\n" + p.stdout[-2000:])
    loop_s = sum(l[0] for l in loops)
    grain_steps = sum(l[1] * l[2] for l in loops)
    n = loops[-1][2]
    rate = grain_steps / max(loop_s, 1e-9)
    setup_s = max(0.0, wall - loop_s)
    phases = relax_chunks(dt, t_min, t_max, chunk, relieved)
    s_min = chunk * sum(a for a, _b in phases.values())
    s_max = chunk * sum(b for _a, b in phases.values())
    return {"grains": n, "dt": dt, "t_min": t_min, "t_max": t_max, "steps_min": s_min, "steps_max": s_max,
            "phases_max_steps": {k: chunk * b for k, (_a, b) in phases.items()},
            "grain_steps_min": s_min * n, "grain_steps_max": s_max * n,
            "probe": {"steps": sum(l[1] for l in loops), "loop_s": loop_s, "wall_s": wall},
            "rate_grain_steps_per_s": rate, "setup_s": setup_s,
            "min_s": setup_s + s_min * n / rate, "max_s": setup_s + RATE_MARGIN * s_max * n / rate,
            "rate_margin": RATE_MARGIN,
            "how": f"steps {s_min}..{s_max} (t_min..t_max, the at-rest test decides) x {n} grains at the rate "
                   f"of a timed {probe_steps}-step probe of the same script (upper bound x {RATE_MARGIN})"}


def minutes_text(seconds):
    """A duration for people: seconds, minutes or hours."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


def _int(n):
    """An integer with its thousands apart: 999 000."""
    return f"{n:,}".replace(",", " ")


def estimate_text(e):
    """The estimate in one line."""
    return (f"{_int(e['steps_min'])} to {_int(e['steps_max'])} steps (t_min {e['t_min']:.3g} s to t_max "
            f"{e['t_max']:.3g} s; the at-rest test decides) x {_int(e['grains'])} grains = "
            f"{e['grain_steps_min']:.3g} to {e['grain_steps_max']:.3g} grain-steps; at "
            f"{e['rate_grain_steps_per_s']:.3g} grain-steps/s (a {e['probe']['steps']}-step probe, "
            f"{e['probe']['wall_s']:.1f} s): {minutes_text(e['min_s'])} to {minutes_text(e['max_s'])}")


class HertzProgress:
    """Reads the Hertz run's screen output as it streams: the thermo lines (step atoms ke c_rke c_fbase
    c_fcyl v_weight, every chunk) and the RELAXED lines that end each phase; every `every` seconds it
    logs the step, the phase, the kinetic energy against the at-rest threshold, the elapsed time and the
    most time left: the remaining steps of the phase and of the phases after it at their t_max share,
    at the rate of this run over its last WINDOW seconds (the rate falls as the run goes on)."""

    WINDOW = 60.0

    def __init__(self, estimate, E_pi, ke_fraction, log, every=15.0):
        self.e, self.E_pi, self.ke_fraction, self.log, self.every = estimate, E_pi, ke_fraction, log, every
        self.phases = list(estimate["phases_max_steps"])
        self.done = {}               # phase -> step it ended at
        self.t0 = time.time()
        self.last_log = self.t0
        self.first = None            # (time, step) of the first thermo line
        self.history = []            # (time, step) of every thermo line
        self.step, self.ekin = 0, None
        self.lines = []              # every line, for the RELAXED parse and the error message

    def phase(self):
        return next((p for p in self.phases if p not in self.done), self.phases[-1])

    def max_left_steps(self):
        cur = self.phase()
        start = max(self.done.values(), default=0)
        m = self.e["phases_max_steps"]
        later = self.phases[self.phases.index(cur) + 1:]
        return max(0, start + m[cur] - self.step) + sum(m[p] for p in later)

    def feed(self, line):
        self.lines.append(line)
        w = line.split()
        r = re.match(r"RELAXED (\w+) steps (\d+)", line)
        if r:
            self.done[r.group(1)] = int(r.group(2))
            return
        if len(w) == 7 and w[0].isdigit():
            try:
                ke, rke = float(w[2]), float(w[3])
            except ValueError:
                return
            self.step, self.ekin = int(w[0]), ke + rke
            now = time.time()
            if self.first is None:
                self.first = (now, self.step)
            self.history.append((now, self.step))
            if now - self.last_log >= self.every:
                self.last_log = now
                self.log(self.text(now))

    def text(self, now):
        t_first, s_first = next(((t, st) for t, st in self.history if now - t <= self.WINDOW), self.first)
        if now - t_first < 1e-6:
            t_first, s_first = self.first
        rate = (self.step - s_first) / max(now - t_first, 1e-9)   # steps/s, over the window
        left = self.max_left_steps() / rate if rate > 0 else float("inf")
        cur = self.phase()
        target = self.ke_fraction * (100 if cur == "packing" else 1) * self.E_pi
        ek = "" if self.ekin is None else f", E_k/E_pi {self.ekin / self.E_pi:.2g} (at rest below {target / self.E_pi:.0e})"
        return (f"  Hertz run: step {_int(self.step)} of at most {_int(self.e['steps_max'])}, phase {cur}{ek}; "
                f"{minutes_text(now - self.t0)} elapsed, at most {minutes_text(left)} left")


def _run_streaming(cmd, cwd, progress):
    """Run cmd, its screen output (stdout and stderr) fed line by line to progress.feed as it comes."""
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1)
    for line in p.stdout:
        progress.feed(line.rstrip("\n"))
    rc = p.wait()
    out = "\n".join(progress.lines)
    if rc != 0:
        raise RuntimeError(" ".join(map(str, cmd)) + f" failed (status {rc}):\n" + out[-3000:])
    return out


def packing_has_case_stiffness(case, packing):
    """Whether a packing restart was made with the case's linear stiffnesses (its packing.key: kn and
    kn_wall as the contact springs ran them), as the force map requires; False when unknown."""
    key = Path(packing).parent / "packing.key"
    if not key.exists():
        return False
    vals = dict(l.split("=", 1) for l in key.read_text().splitlines() if "=" in l)
    dv = case["derived"]["dem"]
    try:
        return all(abs(float(vals[k]) / dv[c] - 1) < 1e-9 for k, c in (("kn", "kn_contact"), ("kn_wall", "kn_wall_contact")))
    except (KeyError, ValueError, ZeroDivisionError):
        return False


def _last_frame(path, ncols):
    """The last frame of a LIGGGHTS text dump, as an (n, ncols) array."""
    lines = Path(path).read_text().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ENTRIES") or l.startswith("ITEM: ATOMS"))
    rows = [l.split() for l in lines[start + 1:] if l.strip()]
    return np.array(rows, dtype=float).reshape(-1, ncols)


# ---------------------------------------------------------------- the measurement
def contacts(pp, atoms, r_i):
    """Per-contact normal force, overlap, tangential force, tangential displacement and height.

    pp: rows of compute pair/gran/local (PP_COLUMNS); atoms: rows of the atom dump."""
    out = {}
    fn = np.linalg.norm(pp[:, 12:15], axis=1)
    ft = np.linalg.norm(pp[:, 15:18], axis=1)
    xi = np.linalg.norm(pp[:, 18:21], axis=1)
    delta = pp[:, 21]
    z = 0.5 * (pp[:, 2] + pp[:, 5])
    ok = (delta > 0) & (fn > 0)
    out["pp"] = dict(Fn=fn[ok], delta=delta[ok], Ft=ft[ok], xi=xi[ok], z=z[ok])
    x, y, zz, R = atoms[:, 1], atoms[:, 2], atoms[:, 3], atoms[:, 4]
    rho = np.hypot(x, y)
    walls = []
    # the base z = 0 (normal +z) and the cylinder r_i (normal towards the axis)
    nb = np.zeros((len(x), 3))
    nb[:, 2] = 1.0
    with np.errstate(invalid="ignore", divide="ignore"):
        nc = -np.stack([x / rho, y / rho, np.zeros_like(x)], axis=1)
    for F, H, n, overlap in ((atoms[:, 5:8], atoms[:, 8:11], nc, R - (r_i - rho)),
                             (atoms[:, 11:14], atoms[:, 14:17], nb, R - zz)):
        Fn_vec = np.sum(F * n, axis=1)
        Ft = np.linalg.norm(F - Fn_vec[:, None] * n, axis=1)
        touch = (overlap > 0) & (Fn_vec > 0)
        walls.append(dict(Fn=Fn_vec[touch], delta=overlap[touch], Ft=Ft[touch],
                          xi=np.linalg.norm(H, axis=1)[touch], z=zz[touch]))
    out["pw"] = {k: np.concatenate([w[k] for w in walls]) for k in walls[0]}
    out["pw_counts"] = {"cylinder": int(len(walls[0]["Fn"])), "base": int(len(walls[1]["Fn"]))}
    return out


def aggregate(k, w):
    """Force-weighted mean (the linear stiffness), plain mean, percentiles of the per-contact k."""
    if len(k) == 0:
        return None
    return {"force_weighted_mean": float(np.sum(w * k) / np.sum(w)),
            "mean": float(np.mean(k)),
            "percentiles": {str(p): float(v) for p, v in zip(PERCENTILES, np.percentile(k, PERCENTILES))},
            "contacts": int(len(k))}


def secant_stiffnesses(c, min_xi_fraction=1e-6):
    """The four secant stiffnesses of a set of contacts (contacts()). A tangential displacement below
    min_xi_fraction of the overlap (a spring that has not been loaded) gives no k_t."""
    res = {}
    for kind, key_n, key_t in (("pp", "kn", "ks"), ("pw", "kn_wall", "ks_wall")):
        s = c[kind]
        kn = s["Fn"] / s["delta"]
        a = aggregate(kn, s["Fn"])
        if a is not None:
            a["ratio_of_sums"] = float(np.sum(s["Fn"]) / np.sum(s["delta"]))
            a["tangent_force_weighted_mean"] = 1.5 * a["force_weighted_mean"]
        res[key_n] = a
        t = (s["xi"] > min_xi_fraction * s["delta"]) & (s["Ft"] > 0)
        kt = s["Ft"][t] / s["xi"][t]
        a = aggregate(kt, s["Ft"][t])
        if a is not None:
            a["ratio_of_sums"] = float(np.sum(s["Ft"][t]) / np.sum(s["xi"][t]))
        res[key_t] = a
    return res


def pfc_ball(contact):
    """The same stiffnesses as PFC3D ball and wall properties (series at a contact)."""
    def fw(key):
        return contact[key]["force_weighted_mean"] if contact.get(key) else None

    out = {}
    for kb, kw in (("kn", "kn_wall"), ("ks", "ks_wall")):
        ball = 2 * fw(kb) if fw(kb) else None
        out[kb] = ball
        kc = fw(kw)
        out[kw] = (1.0 / (1.0 / kc - 1.0 / ball)) if (ball and kc and kc < ball) else None
    return out


def height_profile(c, nbins):
    """Force-weighted mean particle-particle k_n in nbins horizontal slices (bottom first)."""
    s = c["pp"]
    if len(s["z"]) == 0:
        return []
    edges = np.linspace(0, np.max(s["z"]) * (1 + 1e-12), nbins + 1)
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (s["z"] >= lo) & (s["z"] < hi)
        if np.any(m):
            k = s["Fn"][m] / s["delta"][m]
            rows.append({"z_lo": float(lo), "z_hi": float(hi), "contacts": int(np.sum(m)),
                         "kn_force_weighted_mean": float(np.sum(s["Fn"][m] * k) / np.sum(s["Fn"][m]))})
    return rows


def pack(case_path, case, out_dir, driver):
    """The project's packing of the case's column (liggghts-collapse -case, the collapse cut to a few
    steps): returns the packing restart file."""
    pack_dir = Path(out_dir) / "packing"
    pack_dir.mkdir(parents=True, exist_ok=True)
    dt = case["derived"]["dem"]["dt"]
    tmp = pack_dir / "pack_only.toml"
    tmp.write_text(f'include = "{Path(case_path).resolve()}"\nname = "{case["name"]}"\n\n'
                   f'[run]\nend = "time"\nt_max = {20 * dt!r}\noutput_interval = {20 * dt!r}\n'
                   'checkpoint_every = 0\n')
    _run([driver, "-case", str(tmp), "-out", str(pack_dir), "-overwrite", "-echo", "none"], str(pack_dir))
    return pack_dir / "packing.restart"


def calibrate(case_path, out_dir, packing=None, driver=None, dt_fraction=0.04, t_min=None, t_max=None,
              ke_fraction=1e-9, nbins=5, relieve=False, method="hertz_run", log=print, max_minutes=None,
              hertz_command=None, progress_every=15.0, probe_steps=200):
    """The whole measurement; returns the result dictionary (also written to out_dir/stiffness.json).
    method: "hertz_run" (the column relaxed with Hertz-Mindlin contacts, the measurement),
    "force_map" (the linear packing's contact forces mapped through Hertz-Mindlin theory, force_map:
    seconds instead of minutes to hours, an approximation the README compares with the run), or
    "auto": the Hertz run where its estimate (estimate_hertz_run, logged before it starts) is within
    max_minutes, else the force map, if the packing is known to be made with the case's stiffnesses.
    max_minutes (None: no limit): the most the Hertz run may take by its estimate's upper bound; above
    it, method hertz_run (or auto without a usable packing) raises CostLimitExceeded with the estimate
    and the command that forces the run, hertz_command(minutes) (a string; None: no command named).
    During the Hertz run the progress (step, phase, kinetic energy, most time left) is logged every
    progress_every seconds."""
    if method not in ("auto", "hertz_run", "force_map"):
        raise ValueError(f"method = {method!r}: allowed auto, hertz_run, force_map")
    if max_minutes is not None and not max_minutes > 0:
        raise ValueError(f"max_minutes = {max_minutes!r}: allowed (0, inf]")
    t0 = time.time()
    case = load_case(case_path)
    driver = str(driver or build_dir() / "bin" / "liggghts-collapse")
    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    timing = {}
    if packing is None:
        log(f"packing {case_path} ({case['derived']['dem']['n_particles']} spheres) ...")
        packing = pack(case_path, case, out, driver)
        timing["packing_s"] = time.time() - t0
    packing = Path(packing).resolve()
    data = _packing_data(packing, driver, out)

    def by_force_map(extra=None):
        t1 = time.time()
        c = force_map(case, data)
        timing["force_map_s"] = time.time() - t1
        return _result(case_path, case, packing, c, {"method": "force_map", **(extra or {})}, timing, t0, out,
                       nbins)

    if method == "force_map":
        return by_force_map()
    # the Hertz run's own copy of the packing (relieve_overlaps shrinks its grains; the force map, if
    # the estimate sends the tool there, needs the packing's own overlaps)
    hdata = out / "hertz_run.data"
    hdata.write_text(Path(data).read_text())
    shrink, worst = relieve_overlaps(hdata, case["geometry"]["r_i"]) if relieve else (0.0, None)
    if shrink > 0:
        log(f"grains shrunk by {shrink:.3g} m ({shrink / case['dem']['d_p']:.3g} d_p): the packing's overlaps "
            f"(largest {worst['particle_particle']:.3g} m) relieved")
    mu_pack = 0.0
    pj = packing.parent / "packing.json"
    if pj.exists():
        mu_pack = float(json.loads(pj.read_text()).get("mu_pack", 0.0))
    dt = hertz_step(case, dt_fraction)
    # long enough for elastic waves to cross the column many times: the
    # kinetic energy test decides when the column is at rest
    t_min = t_min if t_min is not None else 10 * 2 * math.pi / column_frequency(case)
    t_max = t_max if t_max is not None else max(0.02, 50 * t_min)
    chunk = 500
    t1 = time.time()
    est = estimate_hertz_run(driver, case, hdata, dt, t_min, t_max, ke_fraction, chunk, out, shrink > 0, mu_pack,
                             probe_steps=probe_steps)
    timing["estimate_s"] = time.time() - t1
    log(f"Hertz-Mindlin relaxation (dt = {dt:.4g} s), estimate: {estimate_text(est)}")
    if max_minutes is not None and est["max_s"] > 60 * max_minutes:
        if _over_the_limit(est, max_minutes, method, case, packing, hertz_command, log):
            return by_force_map({"hertz_run_estimate": est, "max_minutes": max_minutes})
    (out / "hertz.in").write_text(hertz_script(case, hdata, dt, t_min, t_max, ke_fraction, chunk, out,
                                               relieved=shrink > 0, mu_pack=mu_pack))
    return _hertz_run(case_path, case, packing, driver, out, est, dt, ke_fraction, shrink, worst, mu_pack, timing,
                      t0, nbins, log, progress_every)


def _packing_data(packing, driver, out):
    """The packing as the data file the Hertz scripts read (two atom types): a
    data file copied, a restart file converted by the engine."""
    data = out / "hertz_packing.data"
    if packing.suffix == ".data":
        text = packing.read_text()
        if re.search(r"^\s*(\d+) atom types", text, flags=re.M).group(1) == "1":
            text = re.sub(r"^(\s*)1 atom types", r"\g<1>2 atom types", text, count=1, flags=re.M)
        data.write_text(text)
    else:
        restart_to_data(driver, packing, data, out)
    return data


def _over_the_limit(est, max_minutes, method, case, packing, hertz_command, log):
    """The Hertz run's estimate is above max_minutes: True when the force map
    is to be used instead (method auto, a packing of the case's stiffnesses),
    else CostLimitExceeded with the estimate and the command that forces it."""
    force = hertz_command(int(math.ceil(est["max_s"] / 60 * 1.2))) if hertz_command else None
    over = (f"the Hertz run may take up to {minutes_text(est['max_s'])} (at least {minutes_text(est['min_s'])}), "
            f"above the limit of {max_minutes:g} min")
    if method == "auto" and packing_has_case_stiffness(case, packing):
        log(f"{over}: the force map of the packing's contact forces instead (seconds)"
            + (f"; to run the Hertz run anyway: {force}" if force else ""))
        return True
    why = ("" if method == "hertz_run" else
           f"; the force map needs a packing made with the case's stiffnesses, and {packing} is not known "
           "to be one (its packing.key does not name them)")
    raise CostLimitExceeded(f"{over}{why}: not run" + (f". To run it anyway: {force}" if force else ""), est)


def _hertz_run(case_path, case, packing, driver, out, est, dt, ke_fraction, shrink, worst, mu_pack, timing, t0,
               nbins, log, progress_every):
    """Runs out/hertz.in with progress lines and measures its contacts."""
    log("Hertz-Mindlin relaxation ...")
    t1 = time.time()
    prog = HertzProgress(est, case["derived"]["dem"]["potential_energy"], ke_fraction, log, every=progress_every)
    stdout = _run_streaming([driver, "-in", str(out / "hertz.in"), "-echo", "none", "-log", str(out / "hertz.log")],
                            str(out), prog)
    timing["hertz_s"] = time.time() - t1
    log(f"Hertz-Mindlin relaxation done: {_int(prog.step)} steps in {minutes_text(timing['hertz_s'])} "
        f"(estimate {minutes_text(est['min_s'])} to {minutes_text(est['max_s'])})")
    phases = {m.group(1): int(m.group(2)) for m in re.finditer(r"RELAXED (\w+) steps (\d+) ekin (\S+)", stdout)}
    m = list(re.finditer(r"RELAXED (\w+) steps (\d+) ekin (\S+)", stdout))
    steps, ekin = (int(m[-1].group(2)), float(m[-1].group(3))) if m and m[-1].group(1) == "frictional" else (None, None)
    c = contacts(_last_frame(out / "pp.txt", PP_COLUMNS), _last_frame(out / "atoms.txt", 17),
                 case["geometry"]["r_i"])
    run = {"method": "hertz_run", "dt": dt, "steps": steps, "steps_fall": phases.get("fall"),
           "steps_packing_friction": phases.get("packing"), "mu_pack": mu_pack,
           "time": steps * dt if steps else None, "kinetic_energy": ekin,
           "kinetic_energy_over_E_pi": ekin / case["derived"]["dem"]["potential_energy"] if ekin is not None else None,
           "at_rest": bool(ekin is not None and ekin < ke_fraction * case["derived"]["dem"]["potential_energy"]),
           "overlap_relief": {"diameter_change": shrink, "over_d_p": shrink / case["dem"]["d_p"],
                              "largest_overlaps_of_the_packing": worst},
           "estimate": est}
    return _result(case_path, case, packing, c, run, timing, t0, out, nbins)


def _result(case_path, case, packing, c, run, timing, t0, out, nbins):
    """The result dictionary of a set of contacts c (contacts() or force_map()), written to
    out/stiffness.json."""
    contact = secant_stiffnesses(c)
    mat = materials(case)
    result = {
        "case": str(case_path),
        "packing": str(packing),
        "n_particles": int(case["derived"]["dem"]["n_particles"]),
        "material": {"youngs_modulus": case["dem"]["youngs_modulus"], "poisson": case["dem"]["poisson"],
                     "wall_youngs_modulus": case["dem"]["wall_youngs_modulus"],
                     "E_star_pp": mat["pp"]["E_star"], "E_star_pw": mat["pw"]["E_star"]},
        "method": run["method"],
        "hertz_run": run,
        "aggregation": "force_weighted_mean = sum F_i k_i / sum F_i over the contacts (F_n for normal, |F_t| "
                       "for tangential stiffness; force_map: F_n for both); k_i = F_n/delta_n, |F_t|/|xi| (secant)",
        "wall_contacts": c["pw_counts"],
        "contact": contact,
        "pfc_ball": pfc_ball(contact),
        "table": {"contact": {k: (contact[k]["force_weighted_mean"] if contact[k] else None)
                              for k in ("kn", "ks", "kn_wall", "ks_wall")}},
        "case_values": {"stiffness_convention": case["dem"]["stiffness_convention"],
                        "stiffness_scale": case["dem"]["stiffness_scale"],
                        **{k: case["dem"][k] for k in ("kn", "ks", "kn_wall", "ks_wall")}},
        "height_profile_pp": height_profile(c, nbins),
    }
    result["table"]["pfc_ball"] = result["pfc_ball"]
    timing["total_s"] = time.time() - t0
    result["run_time"] = timing
    (out / "stiffness.json").write_text(json.dumps(result, indent=2))
    return result


def table_text(result):
    """The four stiffnesses in both conventions, against the case's values."""
    t = result["table"]
    cv = result["case_values"]

    def f(v):
        return "-" if v is None else f"{v:,.0f}".replace(",", " ")

    scale = cv.get("stiffness_scale", 1)
    lines = [f"{'':10s} {'contact':>10s} {'pfc_ball':>10s} {'case':>10s}   (N/m; case convention: "
             f"{cv['stiffness_convention']}" + (f"; its springs run the case's values x {scale:g}" if scale != 1 else "")
             + ")"]
    for k in ("kn", "ks", "kn_wall", "ks_wall"):
        lines.append(f"{k:10s} {f(t['contact'][k]):>10s} {f(t['pfc_ball'][k]):>10s} {f(cv[k]):>10s}")
    return "\n".join(lines)
