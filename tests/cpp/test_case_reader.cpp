// SPDX-License-Identifier: GPL-2.0-or-later
// The C++ case reader: includes, defaults, derived quantities, errors.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/case.hpp"

namespace fs = std::filesystem;
using collapse::CaseError;
using collapse::load_case;

static const fs::path kSource = COLLAPSE_SOURCE_DIR;

TEST(CaseReader, PaperCaseSharesTheBaseMaterial) {
  auto c = load_case((kSource / "cases/paper_strict/a2.0.toml").string());
  EXPECT_EQ(c.name, "paper_strict_a2.0");
  EXPECT_DOUBLE_EQ(c.geometry.r_i, 5.68e-3);
  EXPECT_DOUBLE_EQ(c.geometry.h_i, 2.0 * 5.68e-3);
  EXPECT_DOUBLE_EQ(c.dem.kn, 22000.0);          // from the case
  EXPECT_DOUBLE_EQ(c.dem.restitution, 0.75);    // from the included base
  EXPECT_DOUBLE_EQ(c.sph.bulk_modulus, 5.0e6);  // from the included base
  EXPECT_EQ(c.wall.kind, collapse::WallKind::expanding_cylinder);
  EXPECT_NEAR(c.wall.quasi_static_number, 5e-4, 1e-18);
}

TEST(CaseReader, DerivedDemQuantities) {
  auto c = load_case((kSource / "cases/paper_strict/a0.55.toml").string());
  const double m = 2650.0 * M_PI * std::pow(3.2e-4, 3) / 6.0;
  EXPECT_NEAR(c.dem.mass, m, 1e-12 * m);
  // With the damping of e = 0.75 a contact rebounds at exactly e: check
  // exp(-gamma t_c / (2 m_eff)) = e.
  const double meff = 0.5 * m;
  EXPECT_NEAR(std::exp(-c.dem.gamma_n * c.dem.contact_time / (2.0 * meff)), 0.75, 1e-12);
  EXPECT_NEAR(std::exp(-c.dem.gamma_n_wall * c.dem.contact_time_wall / (2.0 * m)), 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(c.dem.dt, 0.02 * std::min(c.dem.contact_time, c.dem.contact_time_wall));
}

TEST(CaseReader, LatticeCountAndMass) {
  auto pts = collapse::sph_lattice(1.0, 0.5, 0.1);
  // 5 layers of the points of a 20x20 grid inside the unit circle
  long per_layer = 0;
  for (int j = -10; j < 10; ++j)
    for (int i = -10; i < 10; ++i) {
      double x = (i + 0.5) * 0.1, y = (j + 0.5) * 0.1;
      per_layer += (x * x + y * y < 1.0);
    }
  EXPECT_EQ(static_cast<long>(pts.size()), 5 * per_layer);
  // the lattice volume approaches the cylinder's
  EXPECT_NEAR(pts.size() * 1e-3, M_PI * 0.5, 0.03 * M_PI * 0.5);
}

TEST(CaseReader, DruckerPragerPlaneStrain) {
  double a, k;
  collapse::drucker_prager_constants(collapse::DpMatching::plane_strain, 30.0, 1000.0, a, k);
  const double t = std::tan(M_PI / 6);
  EXPECT_NEAR(a, t / std::sqrt(9 + 12 * t * t), 1e-15);
  EXPECT_NEAR(k, 3000.0 / std::sqrt(9 + 12 * t * t), 1e-12);
  double ac, kc;
  collapse::drucker_prager_constants(collapse::DpMatching::compression_cone, 30.0, 1000.0, ac, kc);
  EXPECT_GT(ac, a);  // the outer cone is wider than the plane-strain match
}

TEST(CaseReader, RefusesBadInput) {
  EXPECT_THROW(load_case((kSource / "tests/data/bad_cases/friction_95.toml").string()), CaseError);
  EXPECT_THROW(load_case((kSource / "tests/data/bad_cases/no_such_file.toml").string()), CaseError);
  try {
    load_case((kSource / "tests/data/bad_cases/dem_dt_above_limit.toml").string());
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("stable limit"), std::string::npos);
  }
}

TEST(CaseReader, ResolvedTomlRoundTrips) {
  auto c = load_case((kSource / "cases/demo/a1.0.toml").string());
  fs::path tmp = fs::temp_directory_path() / "collapse_roundtrip_test.toml";
  {
    std::ofstream o(tmp);
    o << c.resolved_toml();
  }
  auto d = load_case(tmp.string());
  fs::remove(tmp);
  EXPECT_EQ(c.resolved_json(), d.resolved_json());
}

TEST(CaseReader, LatticeCountWithoutStoring) {
  for (double dx : {0.1, 0.07, 0.033})
    EXPECT_EQ(collapse::sph_lattice_count(1.0, 0.5, dx),
              static_cast<long>(collapse::sph_lattice(1.0, 0.5, dx).size()));
}

TEST(CaseReader, CaseStoredAsTextReadsBackTheSame) {
  auto c = load_case((kSource / "cases/paper_strict/a0.55.toml").string());
  auto d = collapse::load_case_text(c.resolved_toml(), "stored");
  EXPECT_EQ(d.resolved_toml(), c.resolved_toml());
  EXPECT_EQ(d.dem.n_particles, c.dem.n_particles);
  try {
    collapse::load_case_text("[dem]\nd_p = -1.0\n", "stored.toml");
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("stored.toml:2: dem.d_p = -1 is out of range", 0), 0u) << e.what();
  }
}

TEST(CaseReader, MemoryEstimatesGrowWithTheCounts) {
  auto c = load_case((kSource / "cases/paper_strict/a2.0.toml").string());
  // 38 923 grains of 8 kB over 70 MB; 6320 SPH particles of 1 kB over 20 MB
  EXPECT_DOUBLE_EQ(c.dem.memory_estimate, 70e6 + 8000.0 * c.dem.n_particles);
  EXPECT_DOUBLE_EQ(c.sph.memory_estimate, 20e6 + 1000.0 * c.sph.n_particles);
}

// dem.rotational_resistance_dt_ref: pfc_auto (default), a value in seconds,
// or step; each resolves to its reference step and round-trips.
TEST(CaseReader, RotationalResistanceReferenceStep) {
  const fs::path dir = fs::temp_directory_path() / "collapse_rotres_ref_test";
  fs::create_directories(dir);
  auto with = [&](const std::string& value) {
    fs::path p = dir / "case.toml";
    std::ofstream(p) << "include = \"" << (kSource / "cases/demo/a1.0.toml").string() << "\"\n[dem]\n"
                     << (value.empty() ? "" : "rotational_resistance_dt_ref = " + value + "\n");
    return load_case(p.string());
  };
  using R = collapse::RotationalResistanceReference;
  auto a = with("");
  EXPECT_EQ(a.dem.rotational_resistance_reference, R::pfc_auto);
  EXPECT_DOUBLE_EQ(a.dem.rotational_resistance_dt_ref,
                   collapse::pfc_auto_timestep(a.dem.mass, a.dem.radius, std::max(a.dem.kn, a.dem.kn_wall),
                                               std::max(a.dem.ks, a.dem.ks_wall)));
  EXPECT_DOUBLE_EQ(a.dem.rotational_resistance_step_factor,
                   std::pow(0.95, a.dem.dt / a.dem.rotational_resistance_dt_ref));
  auto b = with("1.5e-4");
  EXPECT_EQ(b.dem.rotational_resistance_reference, R::given);
  EXPECT_DOUBLE_EQ(b.dem.rotational_resistance_dt_ref, 1.5e-4);
  auto s = with("\"step\"");
  EXPECT_EQ(s.dem.rotational_resistance_reference, R::step);
  EXPECT_DOUBLE_EQ(s.dem.rotational_resistance_dt_ref, s.dem.dt);
  EXPECT_DOUBLE_EQ(s.dem.rotational_resistance_step_factor, 0.95);
  for (const auto* c : {&a, &b, &s}) {
    fs::path p = dir / "resolved.toml";
    std::ofstream(p) << c->resolved_toml();
    EXPECT_EQ(load_case(p.string()).resolved_json(), c->resolved_json());
  }
  EXPECT_THROW(with("\"pfc\""), CaseError);
  EXPECT_THROW(with("0.0"), CaseError);
  EXPECT_THROW(with("true"), CaseError);
  fs::remove_all(dir);
}

// dem.stiffness_convention: contact (the values are the springs) or
// pfc_ball (PFC3D ball and wall stiffnesses in series at a contact); the
// contact time, damping and step follow the springs; round-trips.
TEST(CaseReader, StiffnessConvention) {
  const fs::path dir = fs::temp_directory_path() / "collapse_stiffness_convention_test";
  fs::create_directories(dir);
  auto with = [&](const std::string& value) {
    fs::path p = dir / "case.toml";
    std::ofstream(p) << "include = \"" << (kSource / "cases/paper_strict/a1.0.toml").string() << "\"\n[dem]\n"
                     << (value.empty() ? "" : "stiffness_convention = " + value + "\n");
    return load_case(p.string());
  };
  auto c = with("");
  EXPECT_EQ(c.dem.stiffness_convention, collapse::StiffnessConvention::contact);
  EXPECT_DOUBLE_EQ(c.dem.kn_contact, 17000.0);
  EXPECT_DOUBLE_EQ(c.dem.ks_wall_contact, 12500.0);
  auto b = with("\"pfc_ball\"");
  EXPECT_EQ(b.dem.stiffness_convention, collapse::StiffnessConvention::pfc_ball);
  EXPECT_DOUBLE_EQ(b.dem.kn_contact, 8500.0);
  EXPECT_DOUBLE_EQ(b.dem.ks_contact, 7000.0);
  EXPECT_DOUBLE_EQ(b.dem.kn_wall_contact, 17000.0 * 15000.0 / 32000.0);
  EXPECT_DOUBLE_EQ(b.dem.ks_wall_contact, 14000.0 * 12500.0 / 26500.0);
  // half the spring, sqrt(2) the contact time; the given values unchanged
  EXPECT_NEAR(b.dem.contact_time / c.dem.contact_time, std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(b.dem.kn, 17000.0);
  EXPECT_DOUBLE_EQ(b.dem.pfc_auto_dt, c.dem.pfc_auto_dt);
  auto d = collapse::load_case_text(b.resolved_toml(), "stored");
  EXPECT_EQ(d.dem.stiffness_convention, collapse::StiffnessConvention::pfc_ball);
  EXPECT_DOUBLE_EQ(d.dem.kn_contact, 8500.0);
  EXPECT_DOUBLE_EQ(c.dem.wall_youngs_modulus, c.dem.youngs_modulus);
}

// dem.stiffness_scale: every contact spring (after the convention) times the
// scale, the contact time and step as 1/sqrt(scale), the rotational
// resistance's pfc_auto reference step of the unscaled material; the paper
// cases' Table 1 x 1e-3 is the same case as the explicit Table 1 / 1000
// springs with the Table 1 reference step; a scale <= 0 is refused.
TEST(CaseReader, StiffnessScale) {
  const fs::path dir = fs::temp_directory_path() / "collapse_stiffness_scale_test";
  fs::create_directories(dir);
  auto with = [&](const std::string& extra) {
    fs::path p = dir / "case.toml";
    std::ofstream(p) << "include = \"" << (kSource / "cases/paper_strict/a1.0.toml").string() << "\"\n[dem]\n"
                     << extra;
    return load_case(p.string());
  };
  auto one = with("");
  EXPECT_DOUBLE_EQ(one.dem.stiffness_scale, 1.0);
  auto s = with("stiffness_scale = 0.01\n");
  EXPECT_DOUBLE_EQ(s.dem.kn_contact, 170.0);
  EXPECT_DOUBLE_EQ(s.dem.ks_contact, 140.0);
  EXPECT_DOUBLE_EQ(s.dem.kn_wall_contact, 150.0);
  EXPECT_DOUBLE_EQ(s.dem.ks_wall_contact, 125.0);
  EXPECT_NEAR(s.dem.contact_time / one.dem.contact_time, 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.dem.kn, 17000.0);
  EXPECT_DOUBLE_EQ(s.dem.pfc_auto_dt, one.dem.pfc_auto_dt);
  EXPECT_DOUBLE_EQ(s.dem.rotational_resistance_dt_ref, one.dem.rotational_resistance_dt_ref);
  // density scaling: heavier grains, a longer step, the same reference step
  auto heavy = with("density_scale = 10.0\n");
  EXPECT_NEAR(heavy.dem.dt / one.dem.dt, std::sqrt(10.0), 1e-12);
  EXPECT_DOUBLE_EQ(heavy.dem.pfc_auto_dt, one.dem.pfc_auto_dt);
  // with the convention: the series springs, then the scale
  auto b = with("stiffness_scale = 0.01\nstiffness_convention = \"pfc_ball\"\n");
  EXPECT_DOUBLE_EQ(b.dem.kn_contact, 85.0);
  EXPECT_DOUBLE_EQ(b.dem.kn_wall_contact, 0.01 * 17000.0 * 15000.0 / 32000.0);
  // the same springs given directly: the same contacts, but pfc_auto follows them
  auto direct = with("kn = 170.0\nks = 140.0\nkn_wall = 150.0\nks_wall = 125.0\n");
  EXPECT_DOUBLE_EQ(direct.dem.kn_contact, s.dem.kn_contact);
  EXPECT_DOUBLE_EQ(direct.dem.dt, s.dem.dt);
  EXPECT_NEAR(direct.dem.pfc_auto_dt / s.dem.pfc_auto_dt, 10.0, 1e-12);
  auto stored = collapse::load_case_text(s.resolved_toml(), "stored");
  EXPECT_DOUBLE_EQ(stored.dem.stiffness_scale, 0.01);
  EXPECT_DOUBLE_EQ(stored.dem.kn_contact, 170.0);
  auto paper = load_case((kSource / "cases/paper/a1.0.toml").string());
  auto strict = load_case((kSource / "cases/paper_strict/a1.0.toml").string());
  EXPECT_DOUBLE_EQ(paper.dem.kn_contact, 17.0);
  EXPECT_DOUBLE_EQ(paper.dem.rotational_resistance_dt_ref, strict.dem.rotational_resistance_dt_ref);
  for (const char* bad : {"stiffness_scale = 0.0\n", "stiffness_scale = -0.01\n", "stiffness_scale = \"soft\"\n"}) {
    try {
      with(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const CaseError& e) {
      EXPECT_NE(std::string(e.what()).find("dem.stiffness_scale"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}
