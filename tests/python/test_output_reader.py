# SPDX-License-Identifier: GPL-2.0-or-later
"""collapse.output.RunFile on files written with h5py in the shared schema,
including a run killed while writing (status 'running', ragged series, a
half-written frame). The files come from fake_run.write_fake_run."""

import math
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.abspath(os.path.join(HERE, "..", "..", "scripts"))
if SCRIPTS not in sys.path:
    sys.path.insert(0, SCRIPTS)

from collapse import metrics as M  # noqa: E402
from collapse.output import STANDARD_SERIES, RunFile, open_run  # noqa: E402

if HERE not in sys.path:
    sys.path.insert(0, HERE)
from fake_run import write_fake_run  # noqa: E402


def test_reads_completed_file(tmp_path):
    p = write_fake_run(str(tmp_path / "dem.h5"), "dem", 2.0)
    with RunFile(p) as rf:
        assert rf.solver == "dem" and rf.completed
        assert rf.case["geometry"]["aspect_ratio"] == 2.0
        assert rf.attr_float("wall_clock_seconds") == 12.5
        assert math.isnan(rf.attr_float("t_f"))
        s = rf.series
        assert set(STANDARD_SERIES) <= set(s) and "contacts" in s
        assert len(s["time"]) == 21 and s["time"][-1] == pytest.approx(1.0)
        assert rf.unavailable == []
        assert [fr.name for fr in rf.frames] == [f"{k:06d}" for k in range(5)]
        assert rf.frame_times == pytest.approx(np.linspace(0, 1, 5))
        f0 = rf.frame(0)
        assert f0["position"].shape[1] == 3 and f0["radius"].shape == (len(f0["position"]),)
        assert rf.frame_near(0.74).name == "000003"


def test_reads_killed_run(tmp_path):
    p = write_fake_run(str(tmp_path / "sph.h5"), "sph", 0.55, status="running",
                       ragged=True, half_frame=True)
    with RunFile(p) as rf:
        assert rf.status == "running" and not rf.completed
        lens = {len(v) for v in rf.series.values()}
        assert lens == {20}                       # cut to the shortest dataset
        assert len(rf.frames) == 5                # the half-written frame is skipped
        assert "dissipated_friction" in rf.unavailable
        assert not rf.has_series("dissipated_friction")
    m = M.run_metrics(p)
    assert m["status"] == "running"
    assert np.isfinite(m["h_f"]) and np.isfinite(m["r_f"]) and np.isfinite(m["dE_over_Epi"])
    assert np.all(np.isnan(m["share"]["Ef_over_Ed"]))   # SPH has no friction tally


def test_run_metrics_of_fake_run(tmp_path):
    p = write_fake_run(str(tmp_path / "dem.h5"), "dem", 2.0)
    m = M.run_metrics(p)
    ref = M.geometric_deposit(2.0, 30.0)
    assert m["a"] == 2.0 and m["t_f_method"] == "kinetic_energy"
    assert m["t_f"] == pytest.approx(0.8)
    assert m["hf_over_ri"] == pytest.approx(ref["h_f"], rel=0.06)     # coarse: r_i / s = 8
    assert m["dE_over_Epi"] == pytest.approx(ref["dE_over_Epi"], rel=0.03)
    h = m["history"]
    assert h["h_center_over_hi"][0] == pytest.approx(1.0, abs=0.07)
    assert h["h_center_over_hi"][-1] < 0.7
    assert h["t_n"][-1] == pytest.approx(1.25)
    assert np.nanmax(m["share"]["Ef_over_Ed"]) > 0.4


def test_t_f_attribute_is_used(tmp_path):
    p = write_fake_run(str(tmp_path / "sph.h5"), "sph", 1.0, t_f=0.5)
    m = M.run_metrics(p, with_history=False)
    assert (m["t_f"], m["t_f_method"]) == (0.5, "attribute")


def test_open_run_on_missing_or_broken_file(tmp_path):
    assert open_run(str(tmp_path / "none.h5")) is None
    bad = tmp_path / "bad.h5"
    bad.write_bytes(b"not hdf5")
    assert open_run(str(bad)) is None


def test_energy_from_frames_when_series_lacks_it(tmp_path):
    """Without a potential_energy series, E_pi and E_pf come from the first and
    last frames (SPH mass density * dx^3) and agree with the series."""
    p = write_fake_run(str(tmp_path / "sph.h5"), "sph", 2.0)
    ref = M.run_metrics(p, with_history=False)
    import h5py
    with h5py.File(p, "r+") as f:
        f["series/potential_energy"][...] = 0.0
        f["series"].attrs["unavailable"] = list(f["series"].attrs["unavailable"]) + ["potential_energy"]
    m = M.run_metrics(p, with_history=False)
    assert m["E_pi"] == pytest.approx(ref["E_pi"], rel=1e-9)
    assert m["dE_over_Epi"] == pytest.approx(ref["dE_over_Epi"], rel=1e-9)
    assert m["dE_over_Epi"] > 0.5
