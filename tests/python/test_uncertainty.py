# SPDX-License-Identifier: GPL-2.0-or-later
"""The uncertainty of a metric (collapse.uncertainty, docs/uncertainty.md):
Richardson's extrapolation recovers a known order from three rungs of
unequal ratios, a ladder that is not monotone falls back to the two-rung
index, a resolution ladder's metrics are taken at one threshold, the parts
combine in quadrature, and a finding is holds / fails / undecided by its
margin against 2u."""
import json
import math

import pytest

from conftest import SOURCE_DIR, load_script
from fake_run import write_fake_run
from collapse import uncertainty as U
from collapse.metrics import run_metrics


def _convergence():
    return load_script("convergence")


@pytest.mark.parametrize("p", [0.7, 1.0, 1.5, 2.0])
def test_richardson_recovers_a_known_order(p):
    f_inf, C = 1.3, 0.4
    h = [0.4, 0.55, 1.0, 1.7]          # unequal ratios 1.375, 1.82, 1.7; listed coarse-last on purpose
    f = [f_inf + C * x ** p for x in h]
    r = U.richardson(h[::-1], f[::-1])  # any order
    assert r["order"] == pytest.approx(p, rel=1e-9)
    assert r["extrapolated"] == pytest.approx(f_inf, rel=1e-9)
    assert r["converged"] and r["monotone"]
    # the GCI of a rung: 1.25 |f(h) - f_inf| / |f_inf|
    assert r["error"](0.55) == pytest.approx(1.25 * C * 0.55 ** p / f_inf, rel=1e-9)
    # the spacing whose GCI is 2 %
    h2 = r["spacing_for"](0.02)
    assert 1.25 * C * h2 ** p / f_inf == pytest.approx(0.02, rel=1e-9)


def test_a_ladder_that_is_not_monotone_is_not_converged():
    r = U.richardson([1.0, 2.0, 3.0], [1.00, 1.05, 1.02])
    assert not r["monotone"] and not r["converged"] and math.isnan(r["order"])
    # 3 times the spread of the rungs (Eca and Hoekstra 2014), relative to the rung's value
    assert r["error"](2.0) == pytest.approx(3.0 * 0.05 / 1.05)
    assert r["error"](1.0) == pytest.approx(3.0 * 0.05 / 1.00)
    # an order below P_MIN is not convergence either
    f = [1 + 0.1 * x ** 0.2 for x in (1, 2, 4)]
    slow = U.richardson([1, 2, 4], f)
    assert slow["monotone"] and slow["order"] == pytest.approx(0.2, rel=1e-6) and not slow["converged"]
    assert slow["error"](1) == pytest.approx(3.0 * (f[2] - f[0]) / f[0])
    # faster than any order: 1.25 times the spread
    g = [1.0 + 0.1 * x ** 6 for x in (1.0, 1.2, 1.44)]
    fast = U.richardson([1.0, 1.2, 1.44], g)
    assert fast["monotone"] and fast["order"] > U.P_MAX and not fast["converged"]
    assert fast["error"](1.0) == pytest.approx(1.25 * (g[2] - g[0]) / g[0])


def test_packing_sigma_combination_and_resolution():
    assert U.packing_sigma([0.29, 0.30, 0.31]) == pytest.approx(0.01 / 0.30)
    assert math.isnan(U.packing_sigma([0.3]))
    assert U.combine({"packing": 0.03, "discretisation": 0.04, "lever:cfl": None}) == pytest.approx(0.05)
    assert math.isnan(U.combine({}))
    # resolved beyond 2 sqrt(ux^2 + uy^2)
    assert U.resolved(1.29, 0.03, 1.20, 0.04) is False      # 0.09 < 2 x 0.05
    assert U.resolved(1.31, 0.03, 1.20, 0.04) is True
    assert U.resolved(1.3, math.nan, 1.2, 0.01) is None


def test_judge():
    assert U.judge([(0.05, 0.02)]) == "holds"
    assert U.judge([(0.03, 0.02)]) == "undecided"
    assert U.judge([(-0.05, 0.02), (0.5, 0.01)]) == "fails"
    assert U.judge([(0.03, 0.02), (0.5, 0.01)]) == "undecided"
    assert U.judge([(0.001, math.nan)]) == "holds"          # no uncertainty: by the sign
    assert U.judge([]) == "n/a"


def test_merge_keeps_other_parts(tmp_path):
    f = tmp_path / U.FILE_NAME
    U.merge_parts(str(f), "a0.55", "dem", {"packing": {"relative": {"rf_over_ri": 0.03}}}, "cmd 1")
    U.merge_parts(str(f), "a0.55", "dem", {"lever:dt_fraction": {"relative": {"rf_over_ri": 0.04,
                                                                               "hf_over_h0": math.nan}}}, "cmd 2")
    U.merge_parts(str(f), "a2.0", "sph", {"discretisation": {"relative": {"rf_over_ri": 0.1}}}, "cmd 3")
    data = json.loads(f.read_text())       # valid JSON: NaN written as null
    assert data["columns"]["a0.55"]["dem"]["lever:dt_fraction"]["relative"]["hf_over_h0"] is None
    u = U.load(str(tmp_path))
    assert u.rel("dem", "a0.55", "rf_over_ri") == pytest.approx(0.05)
    assert u.rel("sph", "a2.0", "rf_over_ri") == pytest.approx(0.1)
    assert math.isnan(u.rel("dem", "a0.55", "hf_over_h0")) and math.isnan(u.rel("sph", "a0.55", "rf_over_ri"))
    assert U.load(str(tmp_path / "nowhere")) is None
    assert not list(tmp_path.glob("*.lock"))


def test_a_ladder_is_measured_at_its_coarsest_threshold(tmp_path):
    """Three rungs of different sizes: every rung's runout is taken at the
    coarsest rung's threshold; the coarsest rung's own value is unchanged."""
    conv = _convergence()
    got = []
    for s in (0.4e-3, 0.6e-3, 0.9e-3):
        path = tmp_path / f"run{s}.h5"
        write_fake_run(str(path), "sph", 1.0, size=s)
        job = ("sph", "resolution", "sph.dx", s, None, path)
        got.append((job, run_metrics(str(path), with_history=False)))
    assert len({m["runout_threshold"] for _j, m in got}) == 3
    fixed, thr = conv.at_one_threshold(got)
    assert thr == pytest.approx(0.9e-3)
    assert all(m["runout_threshold"] == thr for _j, m in fixed)
    assert fixed[2][1]["r_f"] == got[2][1]["r_f"]
    # a finer rung at the larger threshold runs out less far than at its own
    assert fixed[0][1]["r_f"] < got[0][1]["r_f"]


def test_a_resolution_rung_must_keep_the_column_height(tmp_path):
    conv = _convergence()
    case = SOURCE_DIR / "cases" / "demo" / "a0.55.toml"
    with pytest.raises(SystemExit, match="not a whole number"):
        conv.main([str(case), "--solvers", "sph", "--levers", "resolution",
                   "--rungs", "sph:resolution=0.001", "--uncertainty", "none", "--results", str(tmp_path)])
    assert not list(tmp_path.glob("*/runs"))   # refused before any run


def test_a_study_writes_the_discretisation_part_and_its_table(tmp_path):
    """A resolution ladder of known order through scripts/convergence's
    tables: the order, the extrapolated value, the case rung's GCI and the
    spacing for 2 % are in levers.md's table and in the uncertainty part."""
    from collapse.case import load_case
    conv = _convergence()
    case = load_case(SOURCE_DIR / "cases" / "paper" / "a0.55.toml")
    h_i, own = case["geometry"]["h_i"], case["sph"]["dx"]
    values = [h_i / 4, own, h_i / 8]
    lad = {"sph": {"resolution": ("sph.dx", values, "min")}}
    C = 0.06 / own ** 1.5       # 5 % above f_inf at the case rung
    rows = []
    for h in values:
        r = {"solver": "sph", "lever": "resolution", "value": h, "reference": h == min(values),
             "runout_threshold": h_i / 4, "steps": 1.0, "wall_clock_seconds": 1.0}
        for m in conv.METRICS:
            r[m] = 1.2 + C * h ** 1.5    # f_inf 1.2, p 1.5
        rows.append(r)
    text = conv.discretisation_table(rows, case, lad)
    assert "| r_f/r_i | 1.50 | 1.2 |" in text and "yes |" in text
    parts = conv.uncertainty_parts(rows, case, lad, "sph")
    d = parts["discretisation"]
    assert d["order"]["rf_over_ri"] == pytest.approx(1.5, rel=1e-6)
    assert d["relative"]["rf_over_ri"] == pytest.approx(1.25 * 0.06 / 1.2, rel=1e-6)
    assert d["runout_threshold"] == h_i / 4
    h2 = (0.02 * 1.2 / (1.25 * C)) ** (1 / 1.5)
    assert h2 < own
    assert f"| {case['geometry']['r_i'] / h2:.3g} | {(own / h2) ** 4:.3g} x |" in text
