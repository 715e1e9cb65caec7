# SPDX-License-Identifier: GPL-2.0-or-later
"""Reader for the run files both solvers write (common/output.hpp).

One HDF5 file per run::

    /                 attributes solver, case_name, case_toml, code_version,
                      status, wall_clock_seconds, steps, particles
                      (optional t_f, settled, status_message)
    /series/<name>    1-D float64, one value per output time
    /series@unavailable  standard names the solver does not compute
    /frames/NNNNNN/   datasets position (N x 3), velocity (N x 3), fields;
                      attributes time, step

Usage::

    from collapse.output import RunFile
    with RunFile("results/demo/sph_a2.0.h5") as run:
        run.solver, run.status, run.attrs, run.case
        s = run.series            # dict name -> numpy array, equal lengths
        run.frames                # list of FrameInfo(index, name, time, step)
        f = run.frame(-1)         # dict name -> numpy array (+ 'time', 'step')

The reader is meant to be robust against a run that was killed while writing
(status 'running'): series datasets of unequal length are cut to the shortest
one, frames lacking a position dataset are skipped, and HDF5 file locking is
turned off so a file still held open by a writer can be read.
"""

import os

# A solver may still hold the file open; HDF5 >= 1.10.7 honours this variable.
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")

import json  # noqa: E402
import math  # noqa: E402
import tomllib  # noqa: E402
from dataclasses import dataclass  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402

from .case import _extension  # noqa: E402

# the series every run file has, from the writer itself (common/output.cpp)
STANDARD_SERIES = tuple(_extension().standard_series())

STATUSES = ("running", "completed", "diverged", "interrupted", "failed")


def _decode(value):
    """HDF5 attribute value -> plain Python (str, float, int, list)."""
    if isinstance(value, bytes):
        return value.decode("utf-8", errors="replace")
    if isinstance(value, np.ndarray):
        if value.dtype.kind in ("S", "O", "U"):
            return [_decode(v) for v in value.ravel().tolist()]
        if value.size == 1:
            return value.reshape(()).item()
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


@dataclass(frozen=True)
class FrameInfo:
    index: int   # position in RunFile.frames (0-based, time-ordered)
    name: str    # HDF5 group name, e.g. "000012"
    time: float
    step: int


class RunFile:
    """An open run file. Use as a context manager, or call close()."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self._h5 = h5py.File(self.path, "r")
        self.attrs = {k: _decode(v) for k, v in self._h5.attrs.items()}
        self._series = None
        self._frames = None
        self._case = None

    # -------------------------------------------------------------- basics
    def close(self):
        if self._h5 is not None:
            self._h5.close()
            self._h5 = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def solver(self):
        return str(self.attrs.get("solver", "")).lower()

    @property
    def status(self):
        return str(self.attrs.get("status", "running"))

    @property
    def completed(self):
        return self.status == "completed"

    @property
    def case_name(self):
        return str(self.attrs.get("case_name", ""))

    @property
    def case(self):
        """The resolved case (case_toml attribute) as a nested dict ({} if absent)."""
        if self._case is None:
            text = self.attrs.get("case_toml", "")
            try:
                self._case = tomllib.loads(text) if text else {}
            except tomllib.TOMLDecodeError:
                self._case = {}
        return self._case

    @property
    def derived(self):
        """The derived quantities of the resolved case (the `derived` object of
        the case_json attribute, as `collapse-case --check` prints it; {} if
        absent)."""
        text = self.attrs.get("case_json", "")
        try:
            return dict(json.loads(_decode(text)).get("derived", {})) if text else {}
        except (ValueError, TypeError, AttributeError):
            return {}

    def attr_float(self, name, default=math.nan):
        """A numeric root attribute as float, `default` when absent or not numeric."""
        try:
            v = float(self.attrs[name])
        except (KeyError, TypeError, ValueError):
            return default
        return v

    # -------------------------------------------------------------- series
    @property
    def series(self):
        """dict name -> 1-D float64 array, all cut to the shortest length."""
        if self._series is None:
            out = {}
            grp = self._h5.get("series")
            if isinstance(grp, h5py.Group):
                for name, ds in grp.items():
                    if isinstance(ds, h5py.Dataset) and ds.ndim == 1:
                        try:
                            out[name] = np.asarray(ds[()], dtype=np.float64)
                        except (OSError, ValueError, TypeError):
                            continue
            if out:
                n = min(len(v) for v in out.values())
                out = {k: v[:n] for k, v in out.items()}
            self._series = out
        return self._series

    @property
    def unavailable(self):
        """Standard series names the solver does not compute (stored as zeros)."""
        grp = self._h5.get("series")
        if not isinstance(grp, h5py.Group):
            return list(STANDARD_SERIES[1:])
        v = _decode(grp.attrs.get("unavailable", []))
        if isinstance(v, str):
            v = [s for s in v.replace(",", " ").split() if s]
        return [str(s) for s in v]

    def has_series(self, name):
        return name in self.series and name not in self.unavailable

    # -------------------------------------------------------------- frames
    @property
    def frames(self):
        """Readable frames in time order (list of FrameInfo)."""
        if self._frames is None:
            found = []
            grp = self._h5.get("frames")
            if isinstance(grp, h5py.Group):
                for name in grp.keys():
                    g = grp.get(name)
                    if not isinstance(g, h5py.Group) or "position" not in g:
                        continue
                    t = _decode(g.attrs.get("time", math.nan))
                    step = _decode(g.attrs.get("step", -1))
                    try:
                        t = float(t)
                    except (TypeError, ValueError):
                        t = math.nan
                    try:
                        step = int(step)
                    except (TypeError, ValueError):
                        step = -1
                    key = int(name) if name.isdigit() else len(found)
                    found.append((key, name, t, step))
            found.sort()
            self._frames = [FrameInfo(i, name, t, step)
                            for i, (_, name, t, step) in enumerate(found)]
        return self._frames

    @property
    def frame_times(self):
        return np.array([f.time for f in self.frames], dtype=np.float64)

    def frame(self, which):
        """Arrays of one frame: `which` is an index into .frames (negative ok)
        or a FrameInfo. Returns dict with every dataset plus 'time', 'step'."""
        info = which if isinstance(which, FrameInfo) else self.frames[which]
        g = self._h5["frames"][info.name]
        out = {"time": info.time, "step": info.step}
        for name, ds in g.items():
            if isinstance(ds, h5py.Dataset):
                try:
                    out[name] = np.asarray(ds[()])
                except (OSError, ValueError, TypeError):
                    continue
        return out

    def frame_near(self, t):
        """FrameInfo of the frame whose time is closest to t (None if no frames)."""
        if not self.frames:
            return None
        times = self.frame_times
        return self.frames[int(np.nanargmin(np.abs(times - t)))]


def open_run(path):
    """RunFile for `path`, or None when the file is missing or unreadable."""
    try:
        return RunFile(path)
    except (OSError, ValueError):
        return None
