# SPDX-License-Identifier: GPL-2.0-or-later
"""scripts/convergence's lever table: the DEM noise floor is the scatter of
the seed ladder, and a lever's change is marked unresolved ("~") exactly
when it is below 2 sqrt(2) sigma (the scatter of a difference of two runs)."""
import math
from pathlib import Path

import pytest

from conftest import SOURCE_DIR, load_script
from collapse.case import load_case


def _convergence():
    return load_script("convergence")


def _row(lever, value, reference, steps, dE, **other):
    r = {"solver": "dem", "lever": lever, "value": value, "reference": reference, "steps": steps,
         "hf_over_hi": 1.0, "hf_over_h0": 1.0, "rf_over_ri": 1.3, "r99_over_ri": 1.5, "dE_over_Epi": dE, "Ef_over_Ed": 0.6}
    r.update(other)
    return r


def test_noise_floor_and_marks():
    conv = _convergence()
    case = load_case(SOURCE_DIR / "cases" / "paper" / "a0.55.toml")
    lad = conv.ladders(case, False, "paper")
    lad = {"dem": {k: lad["dem"][k] for k in ("seed", "dt_fraction")}}
    seeds = [0.29, 0.30, 0.31]          # mean 0.30, sample sigma 0.01: 3.33 %
    rows = [_row("seed", 12345 + k, k == 0, 1000, v) for k, v in enumerate(seeds)]
    sigma = 0.01 / 0.30
    threshold = 2 * math.sqrt(2) * sigma   # 9.43 %
    # reference t_c/20 at 0.30: t_c/10 changes dE by +5 % (below) and a third rung by -12 % (above)
    rows += [_row("dt_fraction", 0.05, True, 2000, 0.30), _row("dt_fraction", 0.1, False, 1000, 0.315),
             _row("dt_fraction", 0.02, False, 5000, 0.264)]
    nf = conv.noise_floor(rows)
    assert nf["n"] == 3
    assert nf["dE_over_Epi"] == pytest.approx(sigma, rel=1e-12)
    assert nf["rf_over_ri"] == 0.0
    text = conv.lever_table(rows, case, lad)
    line = {l.split("|")[3].strip(): l for l in text.splitlines() if l.startswith("| DEM | dt_fraction")}
    assert "0.1 (case)" in line and "0.05 (ref)" in line
    assert "+5.0 % ~" in line["0.1 (case)"] and 0.05 < threshold
    assert "-12.0 %" in line["0.02"] and "-12.0 % ~" not in line["0.02"] and 0.12 > threshold
    # cost: steps over the case's rung
    assert line["0.05 (ref)"].split("|")[4].strip() == "2.00"
    assert "DEM noise floor, 3 packings" in text
    # with two seeds there is no noise floor and nothing is marked
    two = [r for r in rows if not (r["lever"] == "seed" and r["value"] == 12347)]
    assert conv.noise_floor(two) is None and "~" not in conv.lever_table(two, case, lad)


def test_recommendations_use_the_same_noise_floor(tmp_path):
    """recommendations.md states the noise floor as the lever table does
    (sigma of the seed ladder and 2 sqrt(2) sigma), not a second definition."""
    conv = _convergence()
    seeds = [0.29, 0.30, 0.31]
    rows = [_row("seed", 12345 + k, k == 0, 1000, v, wall_clock_seconds=10.0) for k, v in enumerate(seeds)]
    for r in rows:
        for m in conv.METRICS:
            r[f"err_{m}"] = abs(r[m] - rows[0][m]) / abs(rows[0][m])
    conv.recommend(rows, tmp_path / "rec.md", "x", False)
    text = (tmp_path / "rec.md").read_text()
    sigma = 0.01 / 0.30
    assert f"dE_over_Epi {sigma:.2%} ({2 * math.sqrt(2) * sigma:.1%})" in text
    assert "3 packings" in text
    # the largest seed deviation (the old definition, 3.33 % here as well,
    # but 0.0 % on r_f) does not appear as a second number
    assert "rf_over_ri 0.00% (0.0%)" in text


def test_rung_labels_name_what_the_rung_is():
    """The stiffness rung states the springs' share of the given values, the
    SPH resolution rung r_i/dx and the column's whole layers h_i/dx."""
    conv = _convergence()
    case = load_case(SOURCE_DIR / "cases" / "paper" / "a0.55.toml")
    assert case["dem"]["stiffness_scale"] == pytest.approx(1e-3)
    assert conv._rung_label(case, "dem.stiffness_scale", 10) == "10 (springs x 0.01)"
    assert conv._rung_label(case, "sph.dx", case["geometry"]["h_i"] / 8) == "r_i/dx 14.5 (h_i/dx 8)"
    assert conv._rung_label(case, "dem.dt_fraction", 0.05) == "0.05"


def test_sph_resolution_rungs_in_whole_layers():
    """--rungs sph:resolution=h_i/N gives dx = h_i / N (the case's own dx
    where that is the same spacing), so a fourth rung joins the runs of the
    preset's three; other forms are refused by name."""
    conv = _convergence()
    case = load_case(SOURCE_DIR / "cases" / "paper" / "a0.55.toml")
    h_i = case["geometry"]["h_i"]
    lad = conv.ladders(case, False, "paper", ["sph:resolution=h_i/4,h_i/6,h_i/8,h_i/12"])
    dxs = lad["sph"]["resolution"][1]
    assert dxs[1] == case["sph"]["dx"]                      # h_i/6 is the case's rung
    assert dxs == [h_i / 4, case["sph"]["dx"], h_i / 8, h_i / 12]
    assert dxs[:3] == conv.ladders(case, False, "paper")["sph"]["resolution"][1]  # the preset's run directories
    with pytest.raises(SystemExit, match="h_i/N"):
        conv.ladders(case, False, "paper", ["sph:resolution=h_i/x"])


def test_runs_find_their_case_with_a_relative_results_directory(tmp_path, monkeypatch):
    """Each rung starts in its own directory: the case file it is given must
    be found from there, also when --results is relative (it was not)."""
    conv = _convergence()
    seen = []

    def fake_run(cmd, stdout=None, stderr=None, env=None, cwd=None):
        case_file = next(a for a in cmd if a.endswith(".toml"))
        seen.append((Path(cwd) / case_file).exists())

        class R:
            returncode = 1
        return R()

    monkeypatch.setattr(conv.subprocess, "run", fake_run)
    monkeypatch.chdir(tmp_path)
    conv.main([str(SOURCE_DIR / "cases" / "demo" / "a0.55.toml"), "--quick", "--solvers", "sph",
               "--levers", "cfl", "--jobs", "1", "--results", "rel"])
    assert seen and all(seen)
