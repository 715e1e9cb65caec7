# SPDX-License-Identifier: GPL-2.0-or-later
"""The resolved case, from the project's one case library.

A case file is read, validated and resolved by the C++ library
``collapse_common`` (common/case.cpp), the same code the solvers run; this
module calls it through the extension ``_collapse_common`` that CMake builds
into ``<build>/python/`` (the build directory is ``$COLLAPSE_BUILD_DIR``,
else ``build/`` next to this repository).

    >>> from collapse.case import load_case
    >>> c = load_case("cases/demo/a2.0.toml")
    >>> c["geometry"]["h_i"], c["derived"]["dem"]["n_particles"]

The result is the dictionary ``collapse-case --check`` prints: every schema
key (sections as nested dicts) plus ``derived`` and ``warnings``. A case
that cannot be run raises CaseError with the library's one-line message
(``FILE:LINE: KEY = VALUE: why, and the allowed range``).

The schema file itself (common/case_schema.toml) is read here only to
generate documentation (schema_markdown) and to write case files
(case_toml).
"""
from __future__ import annotations

import difflib
import glob
import importlib.util
import json
import math
import os
import tomllib
from pathlib import Path

__all__ = ["CaseError", "load_case", "load_schema", "schema_markdown", "case_toml", "SCHEMA_PATH", "estimated_run_seconds", "estimated_end_time",
           "build_dir"]

ROOT = Path(__file__).resolve().parents[2]
SCHEMA_PATH = ROOT / "common" / "case_schema.toml"


class CaseError(Exception):
    """A case file that cannot be run, with a message naming file, line, key, value, range."""


def build_dir() -> Path:
    """The CMake build directory: $COLLAPSE_BUILD_DIR, else build/ next to the repository."""
    return Path(os.environ.get("COLLAPSE_BUILD_DIR") or ROOT / "build")


_EXT = None


def _extension():
    """The compiled case library (<build>/python/_collapse_common*.so)."""
    global _EXT
    if _EXT is None:
        where = build_dir() / "python"
        found = sorted(glob.glob(str(where / "_collapse_common*.so")))
        if not found:
            raise ImportError(f"the case library's Python extension is not built: no _collapse_common*.so in "
                              f"{where} (build the project: cmake -S . -B build && cmake --build build, or set "
                              "COLLAPSE_BUILD_DIR)")
        spec = importlib.util.spec_from_file_location("_collapse_common", found[0])
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        _EXT = mod
    return _EXT


def drucker_prager_constants(matching: str, phi_deg: float, cohesion: float) -> tuple[float, float]:
    """(alpha_phi, k_c) of the Drucker-Prager cone matched to Mohr-Coulomb
    (plane_strain, compression_cone or extension_cone): the solver's own
    formula, common/drucker_prager_matching.hpp."""
    return tuple(_extension().drucker_prager_constants(matching, float(phi_deg), float(cohesion)))


def mohr_coulomb_angles(alpha_phi: float) -> tuple[float, float]:
    """(phi_c, phi_e) in degrees: the friction angles of the Mohr-Coulomb
    pyramids whose compression and extension corners the Drucker-Prager cone
    alpha_phi passes through (the inverse of the meridian matchings,
    common/drucker_prager_matching.hpp)."""
    return tuple(_extension().mohr_coulomb_angles(float(alpha_phi)))


def load_case(path) -> dict:
    """Read, validate and resolve a case file with the C++ library. Raises CaseError."""
    ok, text = _extension().resolve(str(path))
    if not ok:
        raise CaseError(text)
    return json.loads(text)


# ---------------------------------------------------------------- the schema, for documents
class _Spec:
    def __init__(self, section: str, key: str, entry: dict):
        self.section, self.key = section, key
        self.full = f"{section}.{key}" if section else key
        self.type = entry.get("type", "float")
        self.required = bool(entry.get("required", False))
        self.range = entry.get("range")
        self.choices = list(entry.get("choices", []))
        self.unit = entry.get("unit", "")
        self.has_default = "default" in entry
        self.default = entry.get("default")
        self.doc = entry.get("doc", "")
        if self.has_default and self.type == "float":
            self.default = float(self.default)


_SCHEMA = None


def load_schema() -> tuple[dict, set]:
    """The schema as ({full key: spec}, {section names}), in file order."""
    global _SCHEMA
    if _SCHEMA is None:
        with open(SCHEMA_PATH, "rb") as f:
            raw = tomllib.load(f)
        specs, sections = {}, set()
        for name, entry in raw.items():
            if "type" in entry:
                specs[name] = _Spec("", name, entry)
            else:
                sections.add(name)
                for key, sub in entry.items():
                    s = _Spec(name, key, sub)
                    specs[s.full] = s
        _SCHEMA = (specs, sections)
    return _SCHEMA


def _fmt_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        r = repr(v)
        return r[:-2] if r.endswith(".0") else r
    if isinstance(v, str):
        return f'"{v}"'
    return str(v)


def schema_markdown() -> str:
    """The key reference table of docs/case_format.md, generated from the schema."""
    specs, _ = load_schema()
    rows = ["| key | type | default | allowed | unit | meaning |", "|---|---|---|---|---|---|"]
    for full, s in specs.items():
        if s.required:
            default = "**required**"
        elif s.has_default:
            default = f"`{_fmt_value(s.default)}`"
        else:
            default = "—"
        allowed = ", ".join(f"`{c}`" for c in s.choices) if s.choices else (s.range or "")
        doc = s.doc.replace("|", "\\|")
        rows.append(f"| `{full}` | {s.type} | {default} | {allowed} | {s.unit} | {doc} |")
    return "\n".join(rows) + "\n"


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isinf(v) or math.isnan(v):
            raise ValueError("no inf/nan in a case")
        r = repr(v)
        return r if any(ch in r for ch in ".eE") else r + ".0"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    raise TypeError(f"cannot write {v!r} to a case file")


def case_toml(resolved: dict, overrides: dict | None = None) -> str:
    """A loadable case file from a resolved case, with `overrides` ({"sph.dx": 1e-3, ...}) applied.

    Like the C++ Case::resolved_toml, only the key of each pair of
    alternatives that determines the other is written (aspect_ratio, speed)
    and the DEM step as its fraction, unless an override names the other:
    overriding ``wall.quasi_static_number`` drops ``wall.speed``,
    ``geometry.h_i`` drops ``aspect_ratio``, ``dem.dt`` drops nothing."""
    specs, _ = load_schema()
    overrides = dict(overrides or {})
    for k in overrides:
        if k not in specs:
            close = difflib.get_close_matches(k, list(specs), n=1)
            raise CaseError(f"override: unknown key '{k}'" + (f" (did you mean '{close[0]}'?)" if close else ""))
    skip = {"geometry.h_i", "wall.quasi_static_number", "dem.dt"}
    if "geometry.h_i" in overrides:
        skip |= {"geometry.aspect_ratio"}
        skip.discard("geometry.h_i")
    if "wall.quasi_static_number" in overrides:
        skip |= {"wall.speed"}
        skip.discard("wall.quasi_static_number")
    if "dem.dt" in overrides:
        skip.discard("dem.dt")
    kind = overrides.get("wall.kind", resolved["wall"]["kind"])
    if kind != "expanding_cylinder":
        skip |= {"wall.speed", "wall.quasi_static_number"}
    top, sections = [], {}
    for full, spec in specs.items():
        if full == "include" or full in skip:
            continue
        v = overrides[full] if full in overrides else (
            resolved[spec.section][spec.key] if spec.section else resolved[full])
        line = f"{spec.key} = {_toml_value(v)}"
        (sections.setdefault(spec.section, []) if spec.section else top).append(line)
    out = top + [""]
    for sec, lines in sections.items():
        out += [f"[{sec}]"] + lines + [""]
    return "\n".join(out)



# Single-core cost of one particle-step in the production phases, measured
# on the project's 2-core machine (2026-12-16, paper columns): DEM collapse
# about 4e6 particle-steps/s, SPH about 4e5 (material, ghost and wall
# particles together). Only used to order runs, longest first.
_SECONDS_PER_PARTICLE_STEP = {"dem": 2.5e-7, "lammps": 2.5e-7, "sph": 2.5e-6}


def estimated_end_time(resolved: dict) -> float:
    """When a run is expected to end (s): t_max, or, for a run that ends when
    the deposit has settled behind an expanding cylinder, about when the
    cylinder has passed the runout of the geometric deposit at the grains'
    friction angle (collapse.metrics.geometric_deposit, atan dem.mu; the
    wall at its constant speed) plus the settle window, if that is sooner.
    Measured on the paper set (2026-12-24, the SPH runs): a = 0.55 / 1.0 /
    2.0 end at about 0.95 / 1.3 / 1.31 s against 1.04 / 1.24 / 1.35 s by
    this estimate and t_max 2.95 / 2.2 / 1.55 s."""
    from collapse.metrics import geometric_deposit
    run, wall, geo = resolved["run"], resolved["wall"], resolved["geometry"]
    t_max = float(run["t_max"])
    speed = float(wall.get("speed") or 0.0)
    if run.get("end") != "settled" or wall.get("kind") != "expanding_cylinder" or not speed > 0:
        return t_max
    theta = math.degrees(math.atan(float(resolved["derived"]["dem"]["mu"])))
    r_f = geometric_deposit(float(geo["aspect_ratio"]), theta)["r_f"]  # in r_i
    t_end = max(0.0, r_f - 1.0) * float(geo["r_i"]) / speed
    t_end += float(run.get("settle_window", 0.0)) + float(run.get("settle_min_time", 0.0))
    return min(t_max, t_end)


def estimated_run_seconds(resolved: dict, solver: str) -> float:
    """A rough single-core run time: particles x steps to the expected end
    (estimated_end_time) x the cost of a particle-step. A scheduler that
    starts the longest runs first keeps the last core from running alone at
    the end. (Counted to t_max, the paper set's a = 0.55 runs, which settle
    at a third of it, were ranked above the a = 1.0 ones, which take half
    as long again.)"""
    d = resolved["derived"]["sph" if solver == "sph" else "dem"]
    steps = d["steps_to_t_max"] * estimated_end_time(resolved) / float(resolved["run"]["t_max"])
    return d["n_particles"] * steps * _SECONDS_PER_PARTICLE_STEP.get(solver, 1e-7)
