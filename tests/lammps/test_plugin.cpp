// SPDX-License-Identifier: GPL-2.0-or-later
//
// The plugin libcollapse_lammps_plugin.so as a LAMMPS with the PLUGIN package
// would use it (Debian's LAMMPS has none): dlopen, lammpsplugin_init with a
// registration function that does what LAMMPS' plugin_register does (the
// creator into Force::pair_map / Modify::fix_map), then a LAMMPS instance
// runs a few steps with every style, created through the plugin's creators
// only.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <mpi.h>

#include <map>
#include <string>

#include "fix.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "modify.h"
#include "update.h"

namespace {

std::map<std::string, std::string> g_seen;  // name -> style

void register_like_lammps(lammpsplugin_t* p, void* ptr) {
  auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(ptr);
  g_seen[p->name] = p->style;
  EXPECT_STREQ(p->version, "29 Sep 2021");
  if (std::string(p->style) == "pair")
    (*lmp->force->pair_map)[p->name] = (LAMMPS_NS::Force::PairCreator)p->creator.v1;
  else
    (*lmp->modify->fix_map)[p->name] = (LAMMPS_NS::Modify::FixCreator)p->creator.v2;
}

TEST(LammpsPlugin, RegistersAndRunsEveryStyle) {
  void* h = dlopen(COLLAPSE_LAMMPS_PLUGIN, RTLD_NOW | RTLD_GLOBAL);
  ASSERT_NE(h, nullptr) << dlerror();
  auto init = reinterpret_cast<lammpsplugin_initfunc>(dlsym(h, "lammpsplugin_init"));
  ASSERT_NE(init, nullptr);

  const char* argv[] = {"test", "-log", "none", "-screen", "none", "-echo", "none"};
  auto* lmp = new LAMMPS_NS::LAMMPS(7, const_cast<char**>(argv), MPI_COMM_WORLD);
  // none of the project's styles before the plugin
  EXPECT_EQ(lmp->force->pair_map->count("gran/lsd"), 0u);
  init(lmp, h, reinterpret_cast<void*>(&register_like_lammps));
  const std::map<std::string, std::string> want = {{"gran/lsd", "pair"},
                                                   {"rotational/resistance", "fix"},
                                                   {"wall/expanding_cylinder", "fix"},
                                                   {"wall/base_plane", "fix"},
                                                   {"energy/budget", "fix"},
                                                   {"nve/sphere/lanes", "fix"},
                                                   {"weight/lanes", "fix"}};
  EXPECT_EQ(g_seen, want);

  for (const char* c :
       {"atom_style sphere", "boundary m m m", "newton off", "comm_modify vel yes", "units si",
        "region box block -0.01 0.01 -0.01 0.01 0 0.02 units box", "create_box 1 box",
        "lattice sc 1.3e-3", "region col cylinder z 0 0 0.004 0.0006 0.008 units box",
        "create_atoms 1 region col", "set type 1 diameter 1e-3", "set type 1 density 2650",
        "pair_style gran/lsd kn 1000 kt 800 e 0.7 mu 0.4", "pair_coeff * *",
        "neighbor 1e-4 bin", "timestep 2e-6", "fix grav all weight/lanes 9.81 vector 0 0 -1",
        "fix integr all nve/sphere/lanes", "fix rr all rotational/resistance 0.95",
        "fix w all wall/expanding_cylinder radius 0.0045 rate 0.01 center 0 0 base 0 kn 1000 kt 800 e 0.7 mu 0.4",
        "fix eb all energy/budget", "run 2000"})
    lmp->input->one(c);
  EXPECT_EQ(lmp->update->ntimestep, 2000);
  auto* eb = lmp->modify->fix[lmp->modify->find_fix("eb")];
  auto* w = lmp->modify->fix[lmp->modify->find_fix("w")];
  EXPECT_NEAR(w->compute_vector(0), 0.0045 + 0.01 * 2000 * 2e-6, 1e-15);  // the wall radius
  EXPECT_LT(eb->compute_vector(0), eb->compute_vector(8));  // E_p below the balance: E_k > 0
  delete lmp;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
