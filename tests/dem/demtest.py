# SPDX-License-Identifier: GPL-2.0-or-later
"""Helpers for the DEM tests: run liggghts-collapse on a generated input
script in a scratch directory and read back its thermo output."""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

# DEM_DRIVER: the driver under test (liggghts-collapse, or lammps-collapse
# for the engine-neutral tests run again on LAMMPS, tests/lammps).
DRIVER = os.path.abspath(os.environ.get("DEM_DRIVER") or os.environ.get("LIGGGHTS_COLLAPSE") or os.path.join(
    os.environ.get("COLLAPSE_BUILD_DIR", "build"), "bin", "liggghts-collapse"))
LAMMPS = os.path.basename(DRIVER).startswith("lammps")
# A directory of this test process's own for the data files a test writes
# (the engine-neutral tests run on both engines at once under `ctest -j`,
# so a fixed path in /tmp would be written by both).
TMP = tempfile.mkdtemp(prefix="demtest_data_")

HEADER = """atom_style sphere
atom_modify map array
boundary {boundary}
newton off
communicate single vel yes
units si
""" if not LAMMPS else """atom_style sphere
atom_modify map array
boundary {boundary}
newton off
comm_modify vel yes
units si
"""


def sphere_mass(d, rho):
    return rho * math.pi / 6.0 * d ** 3


def gamma_n(meff, kn, e):
    le = math.log(e)
    return 2.0 * math.sqrt(meff * kn) * (-le) / math.sqrt(math.pi ** 2 + le ** 2)


def contact_time(meff, kn, g):
    return math.pi / math.sqrt(kn / meff - (g / (2 * meff)) ** 2)


def impact_of_damped_oscillator(zeta, dtau=2e-4):
    """The normal impact as the damped oscillator x'' + 2 zeta x' + x = 0 in
    the time tau = omega_0 t (omega_0 = sqrt(kn/m_eff)), x the overlap,
    x(0) = 0, x'(0) = 1, integrated step by step (classical Runge-Kutta),
    without the closed-form solution. Returns the contact duration in tau
    (x back to 0) and the restitution -x'(end)/x'(0)."""
    def f(x, v):
        return v, -2.0 * zeta * v - x
    x, v, tau = 0.0, 1.0, 0.0
    while True:
        k1x, k1v = f(x, v)
        k2x, k2v = f(x + 0.5 * dtau * k1x, v + 0.5 * dtau * k1v)
        k3x, k3v = f(x + 0.5 * dtau * k2x, v + 0.5 * dtau * k2v)
        k4x, k4v = f(x + dtau * k3x, v + dtau * k3v)
        xn = x + dtau / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x)
        vn = v + dtau / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if tau > dtau and xn <= 0.0:
            s = x / (x - xn)  # linear interpolation of the crossing within the step
            return tau + s * dtau, -(v + s * (vn - v))
        x, v, tau = xn, vn, tau + dtau


def impact_for_restitution(meff, kn, e):
    """Contact duration (s) of the linear spring-dashpot impact whose
    restitution is e: the damping ratio found by bisection on the integrated
    oscillator (impact_of_damped_oscillator), independent of the closed
    forms of gamma_n and t_c used by the styles."""
    lo, hi = 0.0, 1.0  # restitution 1 at zeta = 0, falls monotonically
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if impact_of_damped_oscillator(mid, 2e-3)[1] > e:
            lo = mid
        else:
            hi = mid
    tau_c, _ = impact_of_damped_oscillator(0.5 * (lo + hi))
    return tau_c / math.sqrt(kn / meff)


def impact_box(zlo, kn, kt, e, mu, dt):
    """The start of a one- or two-sphere impact script: a 2 cm box (its
    floor at zlo), the project's pair with (kn, kt, e, mu), step dt."""
    return HEADER.format(boundary="f f f") + f"""
region box block -0.01 0.01 -0.01 0.01 {zlo} 0.01
create_box 1 box
neighbor 0.0002 bin
neigh_modify delay 0
pair_style gran model lsd kn {kn} kt {kt} e {e} mu {mu}
pair_coeff * *
timestep {dt!r}
"""


def colliding_mixture(d=1e-3, rho=2650.0, kn=1000.0, kt=800.0, e=0.75, mu=0.445):
    """The start of a script in which 216 spheres of three sizes and two
    densities (d, 0.9 d, 1.08 d; rho, rho, 0.8 rho: three masses, so that a
    wrong rounding cannot be right by chance for one value), on a loose
    lattice with pseudo-random velocities, collide in a periodic box with
    the project's pair (friction gives them spins); atoms 1 - 20 form the
    group `few`, the others `rest`. The step: t_c / 50 of two type-1
    spheres. The observables the comparisons print are defined too: the
    kinetic and rotational energies, the centre of mass (v_xc, v_zc) and
    its velocity (v_vc), atom 3's x and vz (in `few`) and atom 50's x and
    vz (in `rest`), whose thermo columns are MIXTURE_COLUMNS. (script,
    dt); the caller adds its fixes, its thermo_style (step, then
    MIXTURE_THERMO and its own) and run. Used by the tests that compare a
    project fix with the engine's own to the bit (nve/sphere/lanes,
    weight/lanes)."""
    m = sphere_mass(d, rho)
    dt = contact_time(m / 2, kn, gamma_n(m / 2, kn, e)) / 50
    pair = (f"pair_style gran/lsd kn {kn} kt {kt} e {e} mu {mu}\n" if LAMMPS else
            f"pair_style gran model lsd kn {kn} kt {kt} e {e} mu {mu}\n")
    return HEADER.format(boundary="p p p") + f"""
region box block 0 0.0066 0 0.0066 0 0.0066
create_box 3 box
lattice sc 0.0011
create_atoms 1 region box
set group all type/fraction 2 0.35 1234
set group all type/fraction 3 0.35 5678
set type 1 diameter {d} density {rho}
set type 2 diameter {0.9 * d} density {rho}
set type 3 diameter {1.08 * d} density {0.8 * rho}
variable ux atom 0.3*sin(7919*x+104729*y*z+1)
variable uy atom 0.3*sin(6007*y+95071*x*z+2)
variable uz atom 0.3*sin(5009*z+87011*x*y+3)
velocity all set v_ux v_uy v_uz
neighbor 2e-4 bin
neigh_modify delay 0
{pair}pair_coeff * *
timestep {dt!r}
group few id <> 1 20
group rest subtract all few
compute erot all erotate/sphere
variable xc equal xcm(all,x)
variable zc equal xcm(all,z)
variable vc equal vcm(all,z)
variable x3 equal x[3]
variable vz3 equal vz[3]
variable x50 equal x[50]
variable vz50 equal vz[50]
""", dt


MIXTURE_COLUMNS = ["KinEng", "c_erot", "v_xc", "v_zc", "v_vc", "v_x3", "v_vz3", "v_x50", "v_vz50"]
MIXTURE_THERMO = "ke c_erot v_xc v_zc v_vc v_x3 v_vz3 v_x50 v_vz50"


def jiggled_block(nx, d, rho, seed=7):
    """A cubic block of nx^3 spheres of diameter d at spacing 0.99 d (each
    one overlapping its neighbours), jiggled by up to 0.5 % of d, with
    random velocities (0.3 m/s) and spins (300 rad/s): the packing on which
    the pair tests compare two implementations. (atoms, velocities, side)."""
    import numpy as np
    a = 0.99 * d
    rng = np.random.default_rng(seed)
    atoms, vel = [], []
    for i in range(nx):
        for j in range(nx):
            for k in range(nx):
                p = (np.array([i, j, k]) + 0.5) * a + rng.uniform(-0.005, 0.005, 3) * d
                atoms.append((d, rho) + tuple(p))
                vel.append(tuple(rng.normal(0, 0.3, 3)) + tuple(rng.normal(0, 300.0, 3)))
    return atoms, vel, nx * a


def write_data(path, box, atoms, vel=None):
    """atoms: rows (diameter, density, x, y, z); vel: rows (vx vy vz wx wy wz)."""
    with open(path, "w") as f:
        f.write("LIGGGHTS data file\n\n%d atoms\n1 atom types\n\n" % len(atoms))
        f.write("%r %r xlo xhi\n%r %r ylo yhi\n%r %r zlo zhi\n\nAtoms\n\n" % tuple(box))
        for i, a in enumerate(atoms):
            f.write("%d 1 %r %r %r %r %r\n" % ((i + 1,) + tuple(a)))
        if vel is not None:
            f.write("\nVelocities\n\n")
            for i, v in enumerate(vel):
                f.write("%d %r %r %r %r %r %r\n" % ((i + 1,) + tuple(v)))


def run(script, workdir=None, nproc=1, extra_args=(), timeout=600, driver=None):
    """Runs the script (with `driver`, default DRIVER); returns (workdir,
    thermo dict of numpy arrays)."""
    workdir = workdir or tempfile.mkdtemp(prefix="demtest_")
    path = os.path.join(workdir, "in.test")
    with open(path, "w") as f:
        f.write(script)
    cmd = [driver or DRIVER, "-in", "in.test", "-echo", "none", "-log", "log.test", "-screen", "none"]
    cmd += list(extra_args)
    env = dict(os.environ)
    if nproc > 1:
        env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
        env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
        cmd = ["mpirun", "--oversubscribe", "-np", str(nproc)] + cmd
    p = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True, timeout=timeout)
    log = open(os.path.join(workdir, "log.test"), errors="replace").read() if os.path.exists(
        os.path.join(workdir, "log.test")) else ""
    if p.returncode != 0 or "ERROR" in log:
        sys.stderr.write(p.stdout[-3000:] + p.stderr[-3000:] + log[-3000:])
        raise RuntimeError(os.path.basename(driver or DRIVER) + " failed (rc %d) in %s"
                           % (p.returncode, workdir))
    return workdir, parse_thermo(log)


def parse_thermo(text):
    cols, data = None, []
    lines = text.splitlines()
    i = 0
    out = {}
    while i < len(lines):
        tok = lines[i].split()
        if tok and tok[0] == "Step":
            cols = tok
            i += 1
            while i < len(lines) and not lines[i].startswith("Loop time"):
                t = lines[i].split()
                if len(t) == len(cols):
                    try:
                        data.append([float(v) for v in t])
                    except ValueError:
                        pass
                i += 1
        i += 1
    if cols is None:
        return out
    arr = np.array(data)
    for k, c in enumerate(cols):
        col = arr[:, k] if len(arr) else np.array([])
        out[c] = col
        # LIGGGHTS prints v_x as x and f_ID[n] as ID[n]: accept both spellings
        for pre in ("v_", "f_", "c_"):
            out.setdefault(pre + c, col)
    return out


def check(name, value, expected, rel, failures):
    err = abs(value - expected) / abs(expected) if expected != 0 else abs(value)
    ok = err <= rel
    print("%-48s measured %.10g expected %.10g rel.err %.3e (tol %.1e) %s"
          % (name, value, expected, err, rel, "ok" if ok else "FAIL"))
    if not ok:
        failures.append(name)


def finish(failures):
    if failures:
        print("FAILED:", ", ".join(failures))
        sys.exit(1)
    print("all checks passed")


def check_le(name, value, tol, failures):
    ok = value <= tol
    print("%-56s %.3e <= %.1e %s" % (name, value, tol, "ok" if ok else "FAIL"))
    if not ok:
        failures.append(name)
