# SPDX-License-Identifier: GPL-2.0-or-later
"""Shared fixtures: where the sources and the build are, and the project's Python on the path."""
import os
import sys
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("COLLAPSE_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BUILD_DIR = Path(os.environ.get("COLLAPSE_BUILD_DIR", SOURCE_DIR / "build"))
sys.path.insert(0, str(SOURCE_DIR / "scripts"))
sys.path.insert(0, str(SOURCE_DIR / "liggghts_plugin" / "calibration"))   # the stiffness calibration


@pytest.fixture(scope="session")
def source_dir() -> Path:
    return SOURCE_DIR


@pytest.fixture(scope="session")
def build_dir() -> Path:
    return BUILD_DIR


@pytest.fixture(scope="session")
def bin_dir() -> Path:
    return BUILD_DIR / "bin"


def load_script(name):
    """One of scripts/ (no .py suffix) imported as a module, for its functions."""
    import importlib.machinery
    import importlib.util
    loader = importlib.machinery.SourceFileLoader(name, str(SOURCE_DIR / "scripts" / name))
    spec = importlib.util.spec_from_loader(name, loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


# The calibration tests' tiny DEM column: the base material, d_p = 0.32 mm,
# softened contacts, no wall, a 0.01 s run.
CALIBRATION_D = 3.2e-4


def write_calibration_case(path, a, r_i):
    """Writes the calibration tests' tiny case (aspect ratio a, radius r_i) to path."""
    path.write_text(f"""include = "{SOURCE_DIR}/cases/base/material.toml"
name = "{path.stem}"
[geometry]
r_i = {r_i!r}
aspect_ratio = {a!r}
[wall]
kind = "none"
[run]
t_max = 0.01
output_interval = 0.005
end = "time"
checkpoint_every = 0
[dem]
d_p = {CALIBRATION_D!r}
kn = 1450.0
ks = 1200.0
kn_wall = 1300.0
ks_wall = 1100.0
dt_fraction = 0.05
[sph]
dx = {CALIBRATION_D!r}
""")
    return path
