# SPDX-License-Identifier: GPL-2.0-or-later
"""Bad case files are refused before any work starts.

Each file in tests/data/bad_cases/ breaks one rule and lists, in lines
``# expect: TEXT``, what its one error message must contain (the key, the
value, the allowed range, the line). collapse-case --check must exit with
status 2 and that one line, the Python API (the same library) must raise
CaseError with it, and the solvers given the same file to run must refuse
it too, without writing any output.
"""
import os
import subprocess
from pathlib import Path

import pytest

from collapse.case import CaseError, load_case

BAD = sorted((Path(__file__).resolve().parents[1] / "data" / "bad_cases").glob("*.toml"))


def expectations(path):
    return [l.split("# expect:", 1)[1].strip() for l in path.read_text().splitlines() if l.startswith("# expect:")]


def test_enough_bad_cases():
    assert len(BAD) >= 12
    for p in BAD:
        assert expectations(p), f"{p.name} states no expectation"


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_python_refuses(path):
    with pytest.raises(CaseError) as e:
        load_case(path)
    msg = str(e.value)
    assert "\n" not in msg.strip(), "one message, one line"
    for x in expectations(path):
        assert x in msg, f"{x!r} not in {msg!r}"


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_cpp_refuses(path, bin_dir):
    r = subprocess.run([str(bin_dir / "collapse-case"), "--check", str(path)], capture_output=True, text=True, timeout=30)
    assert r.returncode != 0
    assert r.stdout == ""
    msg = r.stderr.strip()
    assert msg.startswith("error: ") and msg.count("\n") == 0, msg
    for x in expectations(path):
        assert x in msg, f"{x!r} not in {msg!r}"


# Runs the machine or the output could not carry: each solver must refuse
# them before allocating anything.
RESOURCE_LIMITS = [p for p in BAD if p.stem in (
    "sph_dx_memory", "dem_d_p_memory", "dem_d_p_above_radius", "dem_d_p_above_height", "sph_dx_above_radius",
    "sph_dx_above_height", "output_interval_below_step", "frames_too_many")]


def test_every_resource_limit_has_its_case():
    assert len(RESOURCE_LIMITS) == 8


@pytest.mark.parametrize("solver", ["sph", "liggghts-collapse"])
@pytest.mark.parametrize("path", BAD[:6] + RESOURCE_LIMITS, ids=lambda p: p.stem)
def test_solvers_refuse_before_work(path, solver, bin_dir, tmp_path):
    exe = bin_dir / solver
    if not exe.exists():
        pytest.skip(f"{solver} not built")
    args = [str(exe), str(path), "-o", str(tmp_path / "out.h5")] if solver == "sph" else \
           [str(exe), "-case", str(path), "-out", str(tmp_path / "out")]
    r = subprocess.run(args, capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert r.returncode != 0
    for x in expectations(path):
        assert x in r.stderr, f"{x!r} not in {r.stderr!r}"
    assert r.returncode == 2
    assert not list(tmp_path.rglob("*.h5*")), "a refused case must not write output"


@pytest.mark.parametrize("value", ["0", "two", "2x", "-1", ","])
def test_sph_refuses_a_bad_thread_count_from_the_environment(value, bin_dir, tmp_path):
    """`sph` takes its thread count from OMP_NUM_THREADS when --threads is
    not given (scripts/compare sets it): a value that is not a whole number
    >= 1 stops it before any work, naming the variable and the value."""
    exe = bin_dir / "sph"
    if not exe.exists():
        pytest.skip("sph not built")
    case = Path(__file__).resolve().parents[2] / "tests" / "data" / "demo_fast" / "a1.0.toml"
    r = subprocess.run([str(exe), str(case), "-o", str(tmp_path / "out.h5")], capture_output=True, text=True,
                       timeout=60, cwd=tmp_path, env=dict(os.environ, OMP_NUM_THREADS=value))
    assert r.returncode == 2
    assert f"OMP_NUM_THREADS = '{value}'" in r.stderr and ">= 1" in r.stderr
    assert not list(tmp_path.rglob("*.h5*"))


@pytest.mark.parametrize("value", ["0", "two", "2x", "-1"])
def test_sph_refuses_a_bad_thread_count_option(value, bin_dir, tmp_path):
    """--threads takes the same whole numbers >= 1 as OMP_NUM_THREADS (one
    parser for both): anything else stops `sph` before any work."""
    exe = bin_dir / "sph"
    if not exe.exists():
        pytest.skip("sph not built")
    case = Path(__file__).resolve().parents[2] / "tests" / "data" / "demo_fast" / "a1.0.toml"
    r = subprocess.run([str(exe), str(case), "-o", str(tmp_path / "out.h5"), "--threads", value],
                       capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert r.returncode == 2
    assert "bad value for --threads" in r.stderr
    assert not list(tmp_path.rglob("*.h5*"))
