// SPDX-License-Identifier: GPL-2.0-or-later
//
// _collapse_common: the case library as a Python extension, so that the
// post-processing reads a case exactly as the solvers do (one
// implementation). Used by scripts/collapse/case.py and output.py.
//
//   resolve(path) -> (True, resolved JSON text) or (False, error message)
//   schema_text() -> the embedded case schema (TOML)
//   standard_series() -> the series every run file has (common/output.hpp)
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>

#include "common/case.hpp"
#include "common/output.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_collapse_common, m) {
  m.doc() = "The project's case library (common/case.cpp) for Python.";
  m.def(
      "resolve",
      [](const std::string& path) -> std::pair<bool, std::string> {
        try {
          return {true, collapse::load_case(path).resolved_json(2)};
        } catch (const collapse::CaseError& e) {
          return {false, e.what()};
        }
      },
      py::arg("path"), "Read, validate and resolve a case file: (ok, JSON text or error message).");
  m.def("schema_text", &collapse::case_schema_text, "The case schema (common/case_schema.toml).");
  m.def(
      "standard_series", [] { return collapse::standard_series_names(); },
      "The names of the series every run file has, in their order (common/output.hpp).");
}
