# SPDX-License-Identifier: GPL-2.0-or-later
"""Shared fixtures: where the sources and the build are, and the project's Python on the path."""
import os
import sys
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("COLLAPSE_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BUILD_DIR = Path(os.environ.get("COLLAPSE_BUILD_DIR", SOURCE_DIR / "build"))
sys.path.insert(0, str(SOURCE_DIR / "scripts"))


@pytest.fixture(scope="session")
def source_dir() -> Path:
    return SOURCE_DIR


@pytest.fixture(scope="session")
def build_dir() -> Path:
    return BUILD_DIR


@pytest.fixture(scope="session")
def bin_dir() -> Path:
    return BUILD_DIR / "bin"
