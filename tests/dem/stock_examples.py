# SPDX-License-Identifier: GPL-2.0-or-later
"""Helpers for the stock-example tests (tests/dem/test_stock_tutorials.py,
tests/lammps/test_stock_examples.py): an engine's own example input run by
the engine's stock executable and by the project's driver, and their
thermo output compared line for line.

The project's drivers are the stock engine plus the project's styles
(registered at start-up, no stock style replaced): an input that uses only
stock commands must give the stock executable's output to the last digit.

The one change made to an example, identically for both executables, is
cut_runs (below): its runs are shortened so that the test takes seconds,
and the final state is written (write_data) and compared too, every
atom's position and velocity to the last digit: a thermo line can hide a
difference (LAMMPS' `ke` of a poured system prints -0 when the temperature
compute counted its degrees of freedom before the first insertion)."""
import gzip
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77  # CTest's SKIP_RETURN_CODE for these tests
FINAL = "final.data"  # the state at the end of the cut example


def driver_path(env_name, program):
    """The project's driver under test: $env_name, else the build's bin/program."""
    return os.path.abspath(os.environ.get(env_name) or os.path.join(
        os.environ.get("COLLAPSE_BUILD_DIR", "build"), "bin", program))


def skip(reason):
    """Leave the test as skipped (CTest SKIP_RETURN_CODE 77) with its reason."""
    print(f"SKIPPED: {reason}")
    sys.exit(SKIP)


def cut_runs(text, cap, thermo_every):
    """The example's input with its runs cut to at most `cap` steps and its thermo output every
    `thermo_every` steps (so that a short run still prints many lines to compare):

    - `run N` with a literal N <= cap is kept;
    - any other `run ...` (N > cap, `run N upto`, `run ${var}`) becomes `run cap`: `upto` is dropped,
      so a run that went up to step N now goes cap steps on;
    - `thermo N` becomes `thermo thermo_every`;
    - `write_data final.data` is appended (the state at the end, compared by compare()).

    Nothing else changes (insertion, dumps, variables, seeds). A comment on a changed line goes."""
    out = []
    for line in text.splitlines():
        words = line.split("#", 1)[0].split()
        if words and words[0] == "run" and len(words) >= 2:
            n = words[1]
            if not (n.isdigit() and int(n) <= cap and "upto" not in words[2:]):
                line = f"run {cap}"
        elif words and words[0] == "thermo" and len(words) == 2:
            line = f"thermo {thermo_every}"
        out.append(line)
    out.append(f"write_data {FINAL}")
    return "\n".join(out) + "\n"


def thermo_lines(stdout):
    """The thermo output of a run's screen output: every header line (first word `Step`) and every
    line after it up to the run's `Loop time` line whose first word is a step number (the lines the
    engine prints between them, such as insertion messages and warnings, are left out)."""
    lines, inside = [], False
    for line in stdout.splitlines():
        words = line.split()
        if not words:
            continue
        if words[0] == "Step":
            inside = True
            lines.append(line.rstrip())
        elif words[0] == "Loop" and words[1:2] == ["time"]:
            inside = False
        elif inside and words[0].isdigit():
            lines.append(line.rstrip())
    return lines


def copy_example(src_dir, dest):
    """A private copy of an example's folder (the meshes and data files it reads, an empty post/
    for its dumps), gzipped files unpacked as the example expects them."""
    shutil.copytree(src_dir, dest)
    for root, _dirs, files in os.walk(dest):
        for f in files:
            if f.endswith(".gz"):
                p = os.path.join(root, f)
                with gzip.open(p, "rb") as fi, open(p[:-3], "wb") as fo:
                    shutil.copyfileobj(fi, fo)
                os.remove(p)
    os.makedirs(os.path.join(dest, "post"), exist_ok=True)


def run_example(exe, example_dir, input_name, cap, thermo_every, work, env=None):
    """Run exe on the example's input cut by cut_runs, in a fresh copy of the example's folder
    under work; returns (thermo lines, seconds, the final data file's text)."""
    import time

    d = tempfile.mkdtemp(prefix=os.path.basename(exe) + "_", dir=work)
    os.rmdir(d)
    copy_example(example_dir, d)
    src = os.path.join(d, input_name)
    if not os.path.exists(src) and os.path.exists(src + ".gz"):
        src += ".gz"
    text = open(src).read()
    with open(os.path.join(d, "in.cut"), "w") as f:
        f.write(cut_runs(text, cap, thermo_every))
    t0 = time.time()
    p = subprocess.run([exe, "-in", "in.cut", "-log", "none", "-echo", "none"], cwd=d, capture_output=True,
                       text=True, env=env, timeout=600)
    dt = time.time() - t0
    assert p.returncode == 0, f"{exe} on {input_name} (cut) failed, status {p.returncode}:\n" + \
        p.stdout[-2000:] + p.stderr[-2000:]
    with open(os.path.join(d, FINAL)) as f:
        final = f.read()
    return thermo_lines(p.stdout), dt, final


def compare(name, stock, ours, min_lines, final_stock, final_ours):
    """Assert that the two thermo outputs are equal line for line and have at least min_lines lines,
    and that the final data files are equal after their first line (the engine's banner); on a
    difference, name the first differing line of both."""
    assert len(stock) >= min_lines, f"{name}: only {len(stock)} thermo lines from the stock executable " \
                                    f"(at least {min_lines} expected): the example did not run as written"
    for i, (a, b) in enumerate(zip(stock, ours)):
        assert a == b, f"{name}: thermo line {i + 1} differs:\n  stock : {a}\n  driver: {b}"
    assert len(stock) == len(ours), f"{name}: {len(stock)} thermo lines from the stock executable, " \
                                    f"{len(ours)} from the driver"
    fa, fb = final_stock.splitlines()[1:], final_ours.splitlines()[1:]
    assert sum(1 for l in fa if l.strip()) > 10, f"{name}: the final data file is (nearly) empty"
    for i, (a, b) in enumerate(zip(fa, fb)):
        assert a == b, f"{name}: final data file line {i + 2} differs:\n  stock : {a}\n  driver: {b}"
    assert len(fa) == len(fb), f"{name}: final data files of {len(fa)} and {len(fb)} lines"


def compare_all(stock, driver, examples_dir, examples, cap, thermo_every, min_lines, labels, prefix):
    """Runs each (folder, input) of `examples` under examples_dir with the
    stock executable and with the project's driver, and compares them
    (compare); labels = (stock name, driver name) for the report."""
    assert os.path.exists(driver), f"{driver} not built"
    work = tempfile.mkdtemp(prefix=prefix)
    for d, i in examples:
        name = f"{d}/{i}"
        a, ta, fa = run_example(stock, os.path.join(examples_dir, d), i, cap, thermo_every, work)
        b, tb, fb = run_example(driver, os.path.join(examples_dir, d), i, cap, thermo_every, work)
        compare(name, a, b, min_lines, fa, fb)
        print(f"{name}: {len(a)} thermo lines and the final state identical ({labels[0]} {ta:.1f} s, "
              f"{labels[1]} {tb:.1f} s); last: {a[-1].strip()}")
    shutil.rmtree(work, ignore_errors=True)
    print("OK")


def run_comparison(stock_name, package, examples_dir, examples, missing_hint, cap, thermo_every, min_lines, driver,
                  compressed=False):
    """The whole test: skipped (with the reason) without the stock
    executable `stock_name` (Debian package `package`) or without the
    examples (missing_hint says where they come from), else compare_all.
    compressed: an example may be installed gzipped (input + ".gz")."""
    stock = shutil.which(stock_name)
    if stock is None:
        skip(f"no stock `{stock_name}` executable on PATH (Debian package {package})")
    suffixes = ("", ".gz") if compressed else ("",)
    missing = [f"{d}/{i}" for d, i in examples
               if not any(os.path.exists(os.path.join(examples_dir, d, i + z)) for z in suffixes)]
    if missing:
        skip(f"examples not found in {examples_dir} ({', '.join(missing)}): {missing_hint}")
    compare_all(stock, driver, examples_dir, examples, cap, thermo_every, min_lines,
                (stock_name, os.path.basename(driver)), f"stock_{stock_name}_")
