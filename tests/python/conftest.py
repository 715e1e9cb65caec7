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
