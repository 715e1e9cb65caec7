# SPDX-License-Identifier: GPL-2.0-or-later
"""A run that meets a full disk (here: the file-size limit, `ulimit -f`, the
same refusal as a full file system, common/disk_space.hpp) stops before the
write that would not fit: exit status 74, one line naming the output and
what is left, no zero-byte file, the output readable with its complete
frames and status "failed" ("no space: ..."), and the same command with
--resume / -resume afterwards completes from the checkpoint. SPH resumes to
the bit (the uninterrupted run's last frame); the DEM through a LIGGGHTS
restart, within the resume test's tolerance."""
import os
import resource
import shutil
import subprocess

import h5py
import numpy as np

from conftest import BUILD_DIR, SOURCE_DIR

SPH_CASE = f"""include = "{SOURCE_DIR / 'tests' / 'data' / 'valid_base.toml'}"
name = "fulldisk"
[geometry]
r_i = 5.68e-3
aspect_ratio = 1.0
[wall]
kind = "expanding_cylinder"
quasi_static_number = 1e-3
[run]
end = "time"
t_max = 0.018
output_interval = 0.003
frame_every = 1
checkpoint_every = 2
[sph]
dx = 1.136e-3
bulk_modulus = 5.0e5
cfl = 0.3
"""
# a limit that holds the first frames and the 1 MiB reserve, not the whole run
LIMIT_KIB = 1400


def _limited(kib):
    def pre():
        resource.setrlimit(resource.RLIMIT_FSIZE, (kib * 1024, kib * 1024))
    return pre


def _no_empty_files(folder):
    return [p.name for p in folder.iterdir() if p.is_file() and p.stat().st_size == 0]


def _check_failed_output(path, err, rc):
    assert rc == 74, err[-2000:]
    line = next(l for l in err.splitlines() if "error: no space" in l)
    assert str(path.name) in line and "file-size limit" in line and "resume" in line, line
    with h5py.File(path) as f:
        assert f.attrs["status"] == "failed"
        assert str(f.attrs["status_message"]).startswith("no space")
        frames = len(f["frames"])
        for g in f["frames"].values():   # every frame kept is whole
            assert g["position"].shape[0] > 0 and np.isfinite(g["position"][()]).all()
    return frames


def test_sph_stops_before_the_write_that_does_not_fit_and_resumes(tmp_path):
    case = tmp_path / "c.toml"
    case.write_text(SPH_CASE)
    sph = str(BUILD_DIR / "bin" / "sph")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    full = subprocess.run([sph, str(case), "-o", str(tmp_path / "full.h5"), "--threads", "1", "--quiet"],
                          capture_output=True, text=True, env=env, timeout=300)
    assert full.returncode == 0, full.stderr
    run = tmp_path / "run"
    run.mkdir()
    out = run / "lim.h5"
    cmd = [sph, str(case), "-o", str(out), "--threads", "1", "--quiet"]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300, preexec_fn=_limited(LIMIT_KIB))
    frames = _check_failed_output(out, p.stderr, p.returncode)
    assert 1 <= frames < 7 and (run / "lim.h5.ckpt").exists()
    assert not _no_empty_files(run), _no_empty_files(run)
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as a, h5py.File(tmp_path / "full.h5") as b:
        assert a.attrs["status"] == "completed" and len(a["frames"]) == len(b["frames"]) == 7
        last = sorted(b["frames"])[-1]
        assert np.array_equal(a["frames"][last]["position"][()], b["frames"][last]["position"][()])


def test_dem_stops_before_the_write_that_does_not_fit_and_resumes(tmp_path):
    drv = str(BUILD_DIR / "bin" / "liggghts-collapse")
    case = str(SOURCE_DIR / "tests" / "dem" / "cases" / "resume_column.toml")
    # OpenMPI's shared-memory store writes files larger than the limit: the hash store does not
    env = dict(os.environ, PMIX_MCA_gds="hash", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = lambda out: [drv, "-case", case, "-out", str(out), "-echo", "none", "-screen", "none"]  # noqa: E731
    a, b = tmp_path / "a", tmp_path / "b"
    p = subprocess.run(cmd(a), capture_output=True, text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    b.mkdir()
    for fn in ("packing.restart", "packing.key", "packing.json"):
        shutil.copy(a / fn, b)
    p = subprocess.run(cmd(b), capture_output=True, text=True, env=env, timeout=600, preexec_fn=_limited(1500))
    frames = _check_failed_output(b / "dem.h5", p.stderr, p.returncode)
    assert 1 <= frames < 5 and (b / "checkpoint.restart").exists()
    assert not _no_empty_files(b), _no_empty_files(b)
    r = subprocess.run(cmd(b) + ["-resume"], capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    with h5py.File(a / "dem.h5") as fa, h5py.File(b / "dem.h5") as fb:
        assert fb.attrs["status"] == "completed"
        assert len(fa["series/time"]) == len(fb["series/time"]) and len(fa["frames"]) == len(fb["frames"])
        pa, pb = fa["series/potential_energy"][()], fb["series/potential_energy"][()]
        assert abs(pb[-1] - pa[-1]) < 0.02 * pa[0]
