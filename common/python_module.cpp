// SPDX-License-Identifier: GPL-2.0-or-later
//
// _collapse_common: the case library as a Python extension, so that the
// post-processing reads a case exactly as the solvers do (one
// implementation). Used by scripts/collapse/case.py and output.py.
//
//   resolve(path) -> (True, resolved JSON text) or (False, error message)
//   schema_text() -> the embedded case schema (TOML)
//   standard_series() -> the series every run file has (common/output.hpp)
//   drucker_prager_constants(matching, phi_deg, c) -> (alpha_phi, k_c)
//   mohr_coulomb_angles(alpha_phi) -> (phi_c, phi_e), degrees
//       (common/drucker_prager_matching.hpp, both directions)
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>

#include "common/case.hpp"
#include "common/drucker_prager_matching.hpp"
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
  m.def(
      "drucker_prager_constants",
      [](const std::string& matching, double phi_deg, double c) {
        collapse::DpMatching mm;
        if (matching == "plane_strain") mm = collapse::DpMatching::plane_strain;
        else if (matching == "compression_cone") mm = collapse::DpMatching::compression_cone;
        else if (matching == "extension_cone") mm = collapse::DpMatching::extension_cone;
        else
          throw py::value_error("matching = '" + matching +
                                "': allowed plane_strain, compression_cone, extension_cone (sph.dp_matching)");
        double a = 0, k = 0;
        collapse::drucker_prager_constants(mm, phi_deg, c, a, k);
        return std::make_pair(a, k);
      },
      py::arg("matching"), py::arg("phi_deg"), py::arg("cohesion"),
      "(alpha_phi, k_c) of the Drucker-Prager cone matched to Mohr-Coulomb (common/drucker_prager_matching.hpp).");
  m.def("mohr_coulomb_angles", &collapse::mohr_coulomb_angles, py::arg("alpha_phi"),
        "(phi_c, phi_e) in degrees: the Mohr-Coulomb angles the cone alpha_phi meets on the compression and "
        "extension meridians (common/drucker_prager_matching.hpp).");
}
