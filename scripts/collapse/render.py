# SPDX-License-Identifier: GPL-2.0-or-later
"""The collapse in 3-D: pictures and movies of a results directory, drawn by
ParaView (scripts/render is the command; this module does everything but the
drawing).

What is drawn (per case of the results directory, e.g. a2.0):

- ``render/<case>.png``: one panel per solver and moment, columns the
  solvers (SPH, DEM, and the LAMMPS DEM when it ran), top row the initial
  column (frame 0), bottom row the final deposit (the first frame at or after
  t_f, figures.final_frame_index, the frame fig3/fig4 show). Every particle
  is a lit sphere: a DEM grain of its own radius, an SPH particle of radius
  dx/2. DEM grains are coloured by their displacement from their initial
  position |x(t) - x(0)| (grains are matched by index: both DEM drivers write
  them sorted by atom id); SPH particles by the accumulated equivalent plastic
  strain (the frame dataset ``plastic_strain``, docs/output_schema.md). One
  colour range per quantity and case (0 to the largest final value of the
  case's runs of that method; for the plastic strain its 99.5th percentile,
  higher values drawn at the top colour). Lengths are in mm; every panel has
  the same camera (fitted once per case to every frame of its runs), a ruler
  on the base in front of the column (its length in mm), a grey ring of
  radius r_i on the base (the initial column's footprint), a colour bar and
  a title with the time.
- ``render/<solver>_<case>.mp4``: the run's every output frame with the same
  camera and colour range, the last frame held for a second (ffmpeg,
  H.264).
- ``render/render.json``: what was drawn: cameras, colour ranges, and for
  every picture its panels (pixel rectangle, solver, frame, time).

Data path: the run files are read here with the project's reader
(collapse.output.RunFile, Debian's Python with h5py), each panel's arrays
written to a temporary .npz file, and pvbatch (Debian's python3-paraview,
under xvfb-run) draws them from a job file with render_pvbatch.py; the panels
are put together here (numpy) and the movies assembled by ffmpeg.
"""

import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

from collapse import metrics as M
from collapse.clock import hms
from collapse.figures import KIND, LABEL, OUTPUT_PATTERN, SOLVERS, final_frame_index, output_path
from collapse.locks import atomic, write_atomic
from collapse.output import RunFile

PVBATCH_SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "render_pvbatch.py")
MM = 1e3                      # lengths are handed to ParaView in mm
PLASTIC_PERCENTILE = 99.5     # top of the plastic-strain colour range
REACH_PERCENTILE = 99.9       # the camera frames this fraction of the particles (a few ejected grains may leave it)
VIEWS = ("oblique", "side")
# oblique: a perspective view from 30 degrees off the -y axis, 22 degrees above the base;
# side: a parallel projection along +y (the view of fig3/fig4, but every particle, in 3-D)
OBLIQUE_AZIMUTH, OBLIQUE_ELEVATION, VIEW_ANGLE = 30.0, 22.0, 30.0


class RenderError(Exception):
    """Something the render cannot do, with the path or tool it concerns."""


# ------------------------------------------------------------------ what there is
def find_runs(results_dir, solvers=SOLVERS):
    """{case: {solver: path}} of the solver outputs in results_dir, found by
    figures.OUTPUT_PATTERN (the layout scripts/compare writes)."""
    runs = {}
    for solver in solvers:
        pattern = OUTPUT_PATTERN[solver]
        rx = re.compile("^" + re.escape(pattern).replace(re.escape("{case}"), "(.+)") + "$")
        for p in sorted(glob.glob(os.path.join(glob.escape(results_dir), pattern.format(case="*")))):
            m = rx.match(os.path.relpath(p, results_dir).replace(os.sep, "/"))
            if m and os.path.abspath(output_path(results_dir, solver, m.group(1))) == os.path.abspath(p):
                runs.setdefault(m.group(1), {})[solver] = p
    return runs


def tools():
    """{name: path or None} of the programs the render runs."""
    return {t: shutil.which(t) for t in ("pvbatch", "xvfb-run", "ffmpeg")}


class Run:
    """One solver output, as the render needs it: per frame the granular
    particles' positions (mm), radii (mm) and colour quantity."""

    def __init__(self, path, solver, case):
        self.path, self.solver, self.case, self.kind = path, solver, case, KIND[solver]
        try:
            self.rf = RunFile(path)
        except OSError as e:
            raise RenderError(f"{path}: cannot open: {e}") from e
        if self.rf.solver != self.kind:
            raise RenderError(f"{path}: file says solver {self.rf.solver!r}, expected {self.kind!r}")
        if not self.rf.frames:
            raise RenderError(f"{path}: no frames (group /frames/ has no readable frame)")
        try:
            self.geo = M.case_geometry(self.rf.case, self.kind)
        except (KeyError, ValueError, TypeError) as e:
            raise RenderError(f"{path}: the case_toml attribute lacks the geometry ({e})") from e
        try:
            t_f = M.run_metrics(self.rf, with_history=False)["t_f"]
        except Exception:   # a run without the series the metrics need: its last frame is the deposit
            t_f = math.nan
        self.t_f = t_f
        self.final = final_frame_index(self.rf, t_f)
        self.frames = self.rf.frames
        self._x0 = None
        self.quantity = "displacement" if self.kind == "dem" else "plastic_strain"

    def close(self):
        self.rf.close()

    def arrays(self, which):
        """(position N x 3 mm, radius N mm, colour N, time s) of frame `which`."""
        fr = self.rf.frame(which)
        mask = M.granular_mask(fr)
        pos = np.asarray(fr["position"], float).reshape(-1, 3)[mask]
        if self.kind == "dem":
            if "radius" not in fr:
                raise RenderError(f"{self.path}: frame {self.frames[which].name} has no radius dataset")
            rad = np.asarray(fr["radius"], float).reshape(-1)[mask]
            if self._x0 is None:
                f0 = self.rf.frame(0)
                self._x0 = np.asarray(f0["position"], float).reshape(-1, 3)[M.granular_mask(f0)]
            if len(self._x0) == len(pos):
                col = np.linalg.norm(pos - self._x0, axis=1)
            else:   # grains lost from the run: no matching, drawn in the NaN colour
                col = np.full(len(pos), np.nan)
        else:
            rad = np.full(len(pos), 0.5 * self.geo["size"])
            if "plastic_strain" not in fr:
                raise RenderError(f"{self.path}: frame {self.frames[which].name} has no plastic_strain dataset")
            col = np.asarray(fr["plastic_strain"], float).reshape(-1)[mask]
        return pos * MM, rad * MM, (col * MM if self.kind == "dem" else col), float(fr["time"])


# ------------------------------------------------------------------ camera
def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def nice_length(x):
    """The largest 1, 2 or 5 x 10^k not above x (x > 0)."""
    k = math.floor(math.log10(x))
    for m in (5, 2, 1):
        if m * 10 ** k <= x * (1 + 1e-9):
            return m * 10 ** k
    return 10 ** k


def fit_camera(points, pad, view, width, height):
    """The camera (ParaView's CameraPosition, FocalPoint, ViewUp, ViewAngle,
    ParallelProjection, ParallelScale) that shows every point (M x 3, mm),
    each widened by `pad` (the largest particle radius), in a width x height
    image, leaving margins for the title (top) and the colour bar (right)."""
    points = np.asarray(points, float).reshape(-1, 3)
    if view == "side":
        fwd, up = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])
    else:
        az, el = math.radians(OBLIQUE_AZIMUTH), math.radians(OBLIQUE_ELEVATION)
        fwd = -np.array([-math.sin(az) * math.cos(el), -math.cos(az) * math.cos(el), math.sin(el)])
        up = _unit(np.array([0.0, 0.0, 1.0]) - fwd[2] * fwd)
    right = np.cross(fwd, up)
    aspect = width / height
    # margins in pixels: the title line above, the colour bar (render_pvbatch.BAR_PX) on the right
    fy = min(0.9, max(0.6, 1 - 60 / height))
    fx = min(0.85, max(0.5, 1 - 140 / width))
    if view == "side":
        u, v = points @ right, points @ up
        u0, u1, v0, v1 = u.min() - pad, u.max() + pad, v.min() - pad, v.max() + pad
        scale = max(0.5 * (v1 - v0) / fy, 0.5 * (u1 - u0) / (fx * aspect))
        # centred in the part of the panel left of the colour bar, a little below the title
        focal = (0.5 * (u0 + u1) + (1 - fx) * scale * aspect) * right + \
                (0.5 * (v0 + v1) + 0.5 * (1 - fy) * scale) * up + points[:, 1].mean() * fwd
        return {"position": list(focal - 10 * (scale + np.ptp(points @ fwd)) * fwd), "focal": list(focal),
                "up": list(up), "angle": VIEW_ANGLE, "parallel": 1, "scale": float(scale)}
    # perspective: the nearest camera on the line of sight through the points' centre
    # from which every point, padded, lies inside the (margined) frustum
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    q = points - centre
    t = math.tan(math.radians(VIEW_ANGLE) / 2)
    depth = q @ fwd
    d = max(np.max((np.abs(q @ up) + pad) / (t * fy) - depth), np.max((np.abs(q @ right) + pad) / (t * fx * aspect) - depth))
    # shift the aim right (the colour bar's margin) and up (the title's)
    focal = centre + (1 - fx) * d * t * aspect * right + 0.5 * (1 - fy) * d * t * up
    return {"position": list(focal - d * fwd), "focal": list(focal), "up": list(up), "angle": VIEW_ANGLE,
            "parallel": 0, "scale": float(d * t)}


# ------------------------------------------------------------------ job
def _title(run, which, label):
    t = run.frames[which].time
    tn = f", t/t_f = {t / run.t_f:.2f}" if math.isfinite(run.t_f) and run.t_f > 0 else ""
    return f"{LABEL[run.solver]} {run.case}  {label}  t = {t:.3f} s{tn}"


QUANTITY_TITLE = {"displacement": "displacement (mm)", "plastic_strain": "plastic strain"}


def plan(results_dir, solvers=SOLVERS, cases=None, view="oblique", width=800, height=600,
         movies=True, bare=False, work=None, log=print):
    """Reads the runs and writes the panels' arrays into `work`; returns the
    job (dict) render_pvbatch.py draws, and the pictures to assemble."""
    runs = find_runs(results_dir, solvers)
    if cases:
        missing = [c for c in cases if c not in runs]
        if missing:
            raise RenderError(f"{results_dir}: no output of case(s) {', '.join(missing)} "
                              f"(found: {', '.join(sorted(runs)) or 'none'})")
        runs = {c: runs[c] for c in cases}
    if not runs:
        pats = ", ".join(OUTPUT_PATTERN[s].format(case="*") for s in solvers)
        raise RenderError(f"{results_dir}: no solver output found (looked for {pats})")
    tasks, pictures, movie_list, cameras, ranges, skipped = [], [], [], {}, {}, []
    npz = 0

    def save(run, which, title, cam, rng, png):
        nonlocal npz
        pos, rad, col, _t = run.arrays(which)
        npz += 1
        path = os.path.join(work, f"p{npz:05d}.npz")
        np.savez(path, position=pos.astype(np.float32), radius=rad.astype(np.float32),
                 value=col.astype(np.float32))
        tasks.append({"data": path, "png": png, "title": "" if bare else title, "camera": cam,
                      "quantity": run.quantity, "quantity_title": QUANTITY_TITLE[run.quantity],
                      "range": rng, "ruler": None if bare else cam["ruler"], "bare": bare})

    for case in sorted(runs, key=lambda c: (_aspect(runs[c]), c)):
        opened = []
        for solver in [s for s in SOLVERS if s in runs[case]]:
            try:
                opened.append(Run(runs[case][solver], solver, case))
            except RenderError as e:
                log(f"render: skip {solver} {case}: {e}")
                skipped.append(f"{solver} {case}: {e}")
        if not opened:
            continue
        try:
            # one camera per case: every frame of every run of it inside the view
            # (but for grains beyond the REACH_PERCENTILE of the distance from the axis)
            reach, pad, shown = 0.0, 0.0, []
            finals = {"displacement": [0.0], "plastic_strain": [0.0]}
            rng_pick = np.random.default_rng(0)
            for run in opened:
                for i in range(len(run.frames)):
                    pos, rad, col, _t = run.arrays(i)
                    if len(pos):
                        rr = np.hypot(pos[:, 0], pos[:, 1])
                        keep = rr <= np.percentile(rr, REACH_PERCENTILE)
                        reach = max(reach, float(np.max(rr[keep] + rad[keep])))
                        pad = max(pad, float(np.max(rad)))
                        sel = pos[keep]
                        if len(sel) > 4000:
                            sel = sel[rng_pick.choice(len(sel), 4000, replace=False)]
                        # the outermost points always count
                        shown += [sel, pos[keep][np.argsort(rr[keep])[-200:]]]
                    if i == run.final and np.isfinite(col).any():
                        c = col[np.isfinite(col)]
                        finals[run.quantity].append(float(np.max(c)) if run.quantity == "displacement"
                                                    else float(np.percentile(c, PLASTIC_PERCENTILE)))
            r_i = opened[0].geo["r_i"] * MM
            reach = max(reach, r_i)
            # the ruler: on the base, in front of everything, centred on the axis
            length = nice_length(r_i)
            ruler = {"p1": [-0.5 * length, -1.12 * reach, 0.0], "p2": [0.5 * length, -1.12 * reach, 0.0],
                     "length_mm": length, "r_i": r_i}
            pts = np.vstack(shown + [np.array([ruler["p1"], ruler["p2"], [0.0, -1.4 * reach, 0.0]])])
            cam = fit_camera(pts, pad, view, width, height)
            cam["ruler"] = ruler
            cameras[case] = dict(cam)
            rng = {q: [0.0, max(v) if max(v) > 0 else 1.0] for q, v in finals.items()}
            ranges[case] = rng
            # the picture: columns the solvers, rows initial and final
            panels = []
            for col_i, run in enumerate(opened):
                for row_i, (which, label) in enumerate(((0, "initial"), (run.final, "final"))):
                    png = os.path.join(work, f"{case}_{run.solver}_{label}.png")
                    save(run, which, _title(run, which, label), cam, rng[run.quantity], png)
                    panels.append({"png": png, "row": row_i, "col": col_i, "solver": run.solver,
                                   "moment": label, "frame": run.frames[which].name,
                                   "time": run.frames[which].time})
            pictures.append({"case": case, "panels": panels,
                             "png": os.path.join(results_dir, "render", f"{case}.png")})
            if movies:
                for run in opened:
                    d = os.path.join(work, f"movie_{run.solver}_{case}")
                    os.makedirs(d, exist_ok=True)
                    for i in range(len(run.frames)):
                        save(run, i, _title(run, i, f"frame {i + 1}/{len(run.frames)}"), cam,
                             rng[run.quantity], os.path.join(d, f"{i:05d}.png"))
                    movie_list.append({"solver": run.solver, "case": case, "frames": len(run.frames),
                                       "pattern": os.path.join(d, "%05d.png"),
                                       "mp4": os.path.join(results_dir, "render", f"{run.solver}_{case}.mp4")})
        finally:
            for run in opened:
                run.close()
    if not tasks:
        raise RenderError(f"{results_dir}: no output could be drawn ({'; '.join(skipped)})")
    job = {"width": width, "height": height, "view": view, "tasks": tasks}
    return job, pictures, movie_list, {"cameras": cameras, "ranges": ranges, "skipped": skipped}


def _aspect(solver_paths):
    for path in solver_paths.values():
        try:
            with RunFile(path) as rf:
                return float(rf.case.get("geometry", {}).get("aspect_ratio", math.inf))
        except (OSError, ValueError, TypeError):
            continue
    return math.inf


# ------------------------------------------------------------------ drawing
# xvfb-run -a starts looking for a free X display at :99. Two runs in a row
# there can collide: the first one's Xvfb, still exiting, removes the socket
# of the second one's (measured: 3 "bad X server connection" in 24 runs back
# to back, none in 16 with a random start). So the search starts at a
# display number of its own, and a run that could not connect is retried.
X_FAILURES = ("bad X server connection", "Xvfb failed to start", "cannot open display")


def run_pvbatch(job_path, tool_paths, log=print, attempts=3):
    """Runs render_pvbatch.py on the job under xvfb-run; its progress lines pass through."""
    for attempt in range(1, attempts + 1):
        display = 100 + (os.getpid() * 7919 + int(time.time() * 1000) + 97 * attempt) % 9000
        cmd = [tool_paths["xvfb-run"], "-a", "-n", str(display), tool_paths["pvbatch"], PVBATCH_SCRIPT, job_path]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        tail, x_failed = [], False
        for line in proc.stdout:
            line = line.rstrip("\n")
            if line.startswith("render:"):
                log(line)
            elif line.strip():
                tail = (tail + [line])[-20:]
                x_failed |= any(m in line for m in X_FAILURES)
        rc = proc.wait()
        if rc == 0:
            return
        if x_failed and attempt < attempts:
            log(f"render: the X server (Xvfb) could not be reached; trying again ({attempt + 1}/{attempts})")
            continue
        raise RenderError(f"pvbatch failed (exit {rc}: {' '.join(cmd)}):\n  " + "\n  ".join(tail))


def _read_png(path):
    import matplotlib.image as mpimg
    if not os.path.exists(path):
        raise RenderError(f"{path}: pvbatch wrote no image")
    img = mpimg.imread(path)
    if img.dtype != np.uint8:
        img = np.clip(np.round(img * 255), 0, 255).astype(np.uint8)
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    return img[:, :, :3]


def assemble(picture, width, height):
    """The panels side by side (columns solvers, rows initial / final), one PNG;
    returns the panels' pixel rectangles."""
    import matplotlib.pyplot as plt
    rows = 1 + max(p["row"] for p in picture["panels"])
    cols = 1 + max(p["col"] for p in picture["panels"])
    canvas = np.full((rows * height, cols * width, 3), 255, np.uint8)
    for p in picture["panels"]:
        img = _read_png(p["png"])
        h, w = min(height, img.shape[0]), min(width, img.shape[1])
        y, x = p["row"] * height, p["col"] * width
        canvas[y:y + h, x:x + w] = img[:h, :w]
        p["rect"] = [x, y, width, height]     # left, top, width, height in pixels
    with atomic(picture["png"]) as tmp:
        plt.imsave(tmp, canvas, format="png")
    return [{k: v for k, v in p.items() if k != "png"} for p in picture["panels"]]


def auto_fps(frames):
    """A short movie: about 5 s of collapse (2 to 25 frames a second)."""
    return int(min(25, max(2, round(frames / 5))))


def make_movie(movie, ffmpeg, fps=None):
    fps = fps or auto_fps(movie["frames"])
    with atomic(movie["mp4"]) as tmp:
        cmd = [ffmpeg, "-y", "-loglevel", "error", "-framerate", str(fps), "-i", movie["pattern"],
               "-vf", "tpad=stop_mode=clone:stop_duration=1,format=yuv420p",
               "-c:v", "libx264", "-crf", "20", "-movflags", "+faststart", "-f", "mp4", tmp]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RenderError(f"ffmpeg failed (exit {r.returncode}) on {movie['pattern']}: "
                              f"{r.stderr.strip()[-500:]}")
    return fps


# ------------------------------------------------------------------ all of it
def render(results_dir, solvers=SOLVERS, cases=None, view="oblique", width=800, height=600,
           movies=True, bare=False, fps=None, keep=False, log=print):
    """Pictures and movies of results_dir into results_dir/render/. Returns the manifest."""
    results_dir = os.path.abspath(results_dir)
    if not os.path.isdir(results_dir):
        raise RenderError(f"{results_dir}: not a directory")
    have = tools()
    need = [t for t in ("pvbatch", "xvfb-run") if not have[t]]
    if need:
        raise RenderError(f"{' and '.join(need)} not found on PATH (Debian packages python3-paraview, xvfb; "
                          "scripts/setup.sh installs them)")
    if movies and not have["ffmpeg"]:
        log("render: ffmpeg not found on PATH (Debian package ffmpeg): pictures only, no movies")
        movies = False
    width, height = width + width % 2, height + height % 2    # H.264 wants even sizes
    out_dir = os.path.join(results_dir, "render")
    os.makedirs(out_dir, exist_ok=True)
    work = tempfile.mkdtemp(prefix=".render-", dir=out_dir)
    t0 = time.time()
    try:
        job, pictures, movie_list, info = plan(results_dir, solvers, cases, view, width, height,
                                               movies, bare, work, log)
        n_pic = sum(len(p["panels"]) for p in pictures)
        n_mov = sum(m["frames"] for m in movie_list)
        log(f"render: {results_dir}: {len(pictures)} case(s); pictures {len(pictures)} x "
            f"{n_pic // max(1, len(pictures))} panels = {n_pic} panel renders, movies "
            f"{len(movie_list)} ({' + '.join(str(m['frames']) for m in movie_list) or '0'} frames) = {n_mov}; "
            f"{n_pic + n_mov} renders of {width} x {height} px (read in {hms(time.time() - t0)})")
        job_path = os.path.join(work, "job.json")
        with open(job_path, "w") as f:
            json.dump(job, f)
        run_pvbatch(job_path, have, log)
        manifest = {"results": results_dir, "view": view, "panel_size": [width, height], "pictures": [],
                    "movies": [], **info}
        for p in pictures:
            manifest["pictures"].append({"case": p["case"], "png": os.path.relpath(p["png"], results_dir),
                                         "panels": assemble(p, width, height)})
            log(f"render: wrote {p['png']}")
        for m in movie_list:
            used = make_movie(m, have["ffmpeg"], fps)
            manifest["movies"].append({"solver": m["solver"], "case": m["case"], "frames": m["frames"],
                                       "fps": used, "mp4": os.path.relpath(m["mp4"], results_dir)})
            log(f"render: wrote {m['mp4']} ({m['frames']} frames at {used} per s)")
        manifest["seconds"] = round(time.time() - t0, 1)
        _keep_other_cases(os.path.join(out_dir, "render.json"), manifest)
        write_atomic(os.path.join(out_dir, "render.json"), json.dumps(manifest, indent=1))
        log(f"render: done in {hms(time.time() - t0)} ({out_dir})")
        return manifest
    finally:
        if keep:
            log(f"render: panels and arrays kept in {work}")
        else:
            shutil.rmtree(work, ignore_errors=True)


def _keep_other_cases(path, manifest):
    """A render of some cases (--cases) keeps what render.json says of the others."""
    try:
        with open(path) as f:
            old = json.load(f)
    except (OSError, ValueError):
        return
    drawn = {p["case"] for p in manifest["pictures"]}
    if old.get("view") != manifest["view"] or old.get("panel_size") != manifest["panel_size"]:
        return
    manifest["pictures"] = [p for p in old.get("pictures", []) if p.get("case") not in drawn] + manifest["pictures"]
    manifest["movies"] = [m for m in old.get("movies", []) if m.get("case") not in drawn] + manifest["movies"]
    for key in ("cameras", "ranges"):
        manifest[key] = {**{c: v for c, v in old.get(key, {}).items() if c not in drawn}, **manifest[key]}


def main(argv=None):
    import argparse
    p = argparse.ArgumentParser(prog="scripts/render", description=(
        "Draw the initial column and the final deposit of every run in RESULTS_DIR in 3-D "
        "(ParaView), and a movie of each collapse, into RESULTS_DIR/render/."))
    p.add_argument("results_dir", metavar="RESULTS_DIR", help="what scripts/compare wrote, e.g. results/demo")
    p.add_argument("--solvers", default=",".join(SOLVERS), help="which outputs to draw (default: every one found)")
    p.add_argument("--cases", help="only these cases (comma-separated stems, e.g. a2.0)")
    p.add_argument("--view", choices=VIEWS, default="oblique",
                   help="oblique: perspective from above the front (default); side: parallel, along +y")
    p.add_argument("--size", default="800x600", help="size of one panel in pixels, WxH (default 800x600)")
    p.add_argument("--no-movies", action="store_true", help="the pictures only")
    p.add_argument("--fps", type=int, help="movie frames per second (default: about 5 s per movie)")
    p.add_argument("--bare", action="store_true", help="particles only: no title, colour bar or ruler")
    p.add_argument("--keep", action="store_true", help="keep the panels and arrays (render/.render-*)")
    a = p.parse_args(argv)
    m = re.fullmatch(r"(\d+)x(\d+)", a.size)
    if not m or min(int(m.group(1)), int(m.group(2))) < 32:
        p.error(f"--size {a.size}: expected WxH, each at least 32 (e.g. 800x600)")
    solvers = [s for s in a.solvers.split(",") if s]
    bad = [s for s in solvers if s not in SOLVERS]
    if bad:
        p.error(f"--solvers: unknown {', '.join(bad)} (known: {', '.join(SOLVERS)})")
    try:
        render(a.results_dir, solvers, a.cases.split(",") if a.cases else None, a.view,
               int(m.group(1)), int(m.group(2)), not a.no_movies, a.bare, a.fps, a.keep,
               log=lambda s: print(s, flush=True))
    except RenderError as e:
        print(f"render: error: {e}", file=sys.stderr)
        return 1
    return 0
