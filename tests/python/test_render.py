# SPDX-License-Identifier: GPL-2.0-or-later
"""scripts/render in real ParaView (xvfb-run -a pvbatch) on a tiny results
directory made here: one DEM and one SPH run of a = 1.0 in the shared schema
(fake_run.write_fake_run, r_i/size = 5, a few hundred particles), two frames
each: the column, and a deposit whose particles are the column's moved
outwards and down (so every DEM grain has a displacement and SPH particles a
plastic strain).

- The side view without annotations (--view side --bare, parallel
  projection along +y): the initial column's pixels (everything not white)
  span exactly the column's projected extent (grains' centres +- radius,
  through the camera render.json records) to 2 px, so the camera is the one
  asked for, not reset, and every sphere has its own radius; the deposit is
  wider and lower; the DEM grains are coloured by displacement (dark Viridis
  at rest, green-yellow when moved).
- The default (oblique view, annotated, movies): a 2 x 2 picture that is not
  blank and has dark text and ruler pixels, and one mp4 per run with every
  frame plus the held last second.

Exits 77 (CTest: skipped) when pvbatch or xvfb-run is not installed.
"""

import json
import os
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
from fake_run import R_I, write_fake_run, write_frame_datasets  # noqa: E402

RENDER = os.path.join(ROOT, "scripts", "render")
A = 1.0
SIZE = R_I / 5           # 5 particles per radius: about 350 per frame
SPREAD = 1.8             # the deposit: x, y times this, z (above the lowest centres) divided by its square
W, H = 320, 240          # one panel


@pytest.fixture(scope="module", autouse=True)
def paraview():
    missing = [t for t in ("pvbatch", "xvfb-run") if shutil.which(t) is None]
    if missing:
        pytest.exit(f"SKIP: {' and '.join(missing)} not on PATH (Debian python3-paraview, xvfb: "
                    "scripts/setup.sh installs them)", returncode=77)


def _move_final(path, solver):
    """The last frame = the first frame's particles moved outwards and down."""
    with h5py.File(path, "r+") as f:
        names = sorted(f["frames"])
        x0 = f["frames"][names[0]]["position"][()]
        g = f["frames"][names[-1]]
        x1 = x0 * np.array([SPREAD, SPREAD, 1 / SPREAD ** 2])
        x1[:, 2] += 0.5 * SIZE * (1 - 1 / SPREAD ** 2)      # the lowest layer stays on the base
        for name in list(g):
            del g[name]
        write_frame_datasets(g, solver, x1, SIZE, np.hypot(x1[:, 0], x1[:, 1]) / R_I)
    return x0


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    d = tmp_path_factory.mktemp("render_results")
    os.makedirs(d / "dem_a1.0")
    x0 = _move_final(write_fake_run(str(d / "dem_a1.0" / "dem.h5"), "dem", A, n_frames=2, size=SIZE), "dem")
    _move_final(write_fake_run(str(d / "sph_a1.0.h5"), "sph", A, n_frames=2, size=SIZE), "sph")
    return d, x0


def _run(args, timeout=300):
    t = time.time()
    r = subprocess.run([sys.executable, RENDER, *map(str, args)], capture_output=True, text=True,
                       timeout=timeout)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout, time.time() - t


def _image(path):
    import matplotlib.image as mpimg
    img = mpimg.imread(str(path))
    if img.dtype != np.uint8:
        img = np.round(img * 255).astype(np.uint8)
    return img[:, :, :3].astype(int)


def _panel(img, manifest, solver, moment):
    (pic,) = manifest["pictures"]
    (p,) = [p for p in pic["panels"] if p["solver"] == solver and p["moment"] == moment]
    x, y, w, h = p["rect"]
    return img[y:y + h, x:x + w]


def _bbox(panel):
    """(left, right, top, bottom) pixel rows/columns of the non-white pixels."""
    ink = panel.min(axis=2) < 235
    assert ink.any(), "blank panel"
    cols, rows = np.flatnonzero(ink.any(axis=0)), np.flatnonzero(ink.any(axis=1))
    return cols[0], cols[-1], rows[0], rows[-1]


def _pixel(cam, x, z):
    """Where the point (x, *, z) in mm lands in a W x H panel of the side view
    (parallel projection: ParallelScale is half the height in mm)."""
    f = cam["focal"]
    s = (H / 2) / cam["scale"]
    return W / 2 + (x - f[0]) * s, H / 2 - (z - f[2]) * s


def test_side_view_puts_the_column_where_it_is(results):
    d, x0 = results
    out, sec = _run([d, "--view", "side", "--bare", "--no-movies", "--size", f"{W}x{H}"])
    print(out, f"({sec:.1f} s)")
    assert "4 panel renders" in out
    manifest = json.loads((d / "render" / "render.json").read_text())
    img = _image(d / "render" / "a1.0.png")
    assert img.shape == (2 * H, 2 * W, 3)          # columns SPH, DEM; rows initial, final
    cam = manifest["cameras"]["a1.0"]
    assert cam["parallel"] == 1
    dem0 = _panel(img, manifest, "dem", "initial")
    left, right, top, bottom = _bbox(dem0)
    r = 0.5 * SIZE * 1e3
    xs, zs = x0[:, 0] * 1e3, x0[:, 2] * 1e3
    (el, et), (er, eb) = _pixel(cam, xs.min() - r, zs.max() + r), _pixel(cam, xs.max() + r, zs.min() - r)
    assert abs(left - el) <= 2 and abs(right - er) <= 2, (left, right, el, er)
    assert abs(top - et) <= 2 and abs(bottom - eb) <= 2, (top, bottom, et, eb)
    # the column's aspect on screen: (2 r_i + a grain) wide, (h_i) high
    assert (right - left) / (bottom - top) == pytest.approx((er - el) / (eb - et), rel=0.04)
    assert 0.05 < (dem0.min(axis=2) < 235).mean() < 0.5    # drawn, not blank, not all ink
    # the deposit: wider and lower, on the same base
    l1, r1, t1, b1 = _bbox(_panel(img, manifest, "dem", "final"))
    assert (r1 - l1) > 1.5 * (right - left) and (b1 - t1) < 0.5 * (bottom - top)
    assert abs(b1 - bottom) <= 2
    # DEM colour: at rest dark purple (Viridis' low end), moved grains green to yellow
    ink0 = dem0[dem0.min(axis=2) < 235]
    assert np.median(ink0[:, 2] - ink0[:, 1]) > 20           # blue above green
    fin = _panel(img, manifest, "dem", "final")
    ink1 = fin[fin.min(axis=2) < 235]
    assert (ink1[:, 1] > ink1[:, 2] + 20).mean() > 0.3      # green above blue
    # SPH: the same column at the same place (the same camera, SPH radius dx/2)
    ls, rs, ts, bs = _bbox(_panel(img, manifest, "sph", "initial"))
    assert abs(ls - left) <= 3 and abs(rs - right) <= 3 and abs(bs - bottom) <= 3


def test_default_picture_and_movies(results):
    d, _x0 = results
    out, sec = _run([d, "--size", f"{W}x{H}"])
    print(out, f"({sec:.1f} s)")
    assert "movies 2 (2 + 2 frames)" in out and "[8/8]" in out
    img = _image(d / "render" / "a1.0.png")
    assert img.shape == (2 * H, 2 * W, 3)
    ink = img.min(axis=2) < 235
    assert 0.03 < ink.mean() < 0.6
    assert (img.max(axis=2) < 60).sum() > 200          # black text and ruler
    manifest = json.loads((d / "render" / "render.json").read_text())
    assert manifest["cameras"]["a1.0"]["parallel"] == 0
    for solver in ("sph", "dem"):
        mp4 = d / "render" / f"{solver}_a1.0.mp4"
        assert mp4.stat().st_size > 1000
        if shutil.which("ffprobe"):
            r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                                "-show_entries", "stream=nb_read_frames,width,height", "-of", "json",
                                str(mp4)], capture_output=True, text=True, check=True)
            (st,) = json.loads(r.stdout)["streams"]
            assert (st["width"], st["height"]) == (W, H)
            assert int(st["nb_read_frames"]) >= 2 + 2   # 2 frames at 2 per s, then the last held 1 s
    assert not [p for p in os.listdir(d / "render") if p.startswith(".render-")]   # work files gone


def test_missing_results_named(tmp_path):
    r = subprocess.run([sys.executable, RENDER, str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 1
    assert str(tmp_path) in r.stderr and "dem_{case}/dem.h5" not in r.stderr and "dem_" in r.stderr
