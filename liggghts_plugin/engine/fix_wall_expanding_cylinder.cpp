// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_wall_expanding_cylinder.h"

#include <mpi.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "atom.h"
#include "comm.h"
#include "engine_api.h"
#include "error.h"
#include "input.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"
#include "variable.h"

namespace LAMMPS_NS {

FixWallExpandingCylinder::FixWallExpandingCylinder(LAMMPS* lmp, int narg, char** arg)
    : Fix(lmp, narg, arg) {
  const bool base_only = strcmp(style, "wall/base_plane") == 0;
  try {
    walls_ = collapse::contact::ExpandingCylinderWalls(
        collapse::contact::parse_wall_options(style, base_only, narg - 3, arg + 3));
  } catch (const std::invalid_argument& ex) {
    error->all(FLERR, ex.what());  // names the style, the keyword and the allowed range
  }
  const collapse::contact::WallOptions& o = walls_.opt;
  step0_ = o.have_start_step ? static_cast<bigint>(o.start_step) : update->ntimestep;
  radius_ = fd_.prev = o.r0;
  wall_speed_ = fd_.speed = o.rate;
  nhist_ = walls_.history_per_particle();

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 9;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  time_depend = 1;
  create_attribute = 1;

  grow_arrays(atom->nmax);
  collapse::engine::add_per_atom_callback(atom, comm, this, nhist_);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

FixWallExpandingCylinder::~FixWallExpandingCylinder() {
  collapse::engine::delete_per_atom_callback(atom, id);
  memory->destroy(shear_);
}

int FixWallExpandingCylinder::setmask() { return FixConst::POST_FORCE; }

void FixWallExpandingCylinder::init() {
  if (!collapse::engine::has_spheres(atom)) error->all(FLERR, (std::string("fix ") + style + " requires atom style sphere").c_str());
  const std::string& var = walls_.opt.radius_variable;
  if (!var.empty()) {
    ivar_ = input->variable->find(const_cast<char*>(var.c_str()));
    if (ivar_ < 0)
      error->all(FLERR, ("fix wall/expanding_cylinder: variable " + var + " not found").c_str());
    if (!input->variable->equalstyle(ivar_))
      error->all(FLERR, ("fix wall/expanding_cylinder: variable " + var + " must be equal-style").c_str());
  }
}

double FixWallExpandingCylinder::current_radius(double t) const {
  if (ivar_ >= 0) return input->variable->compute_equal(ivar_);
  return walls_.scheduled_radius(t);
}

void FixWallExpandingCylinder::setup(int) { apply(false); }
void FixWallExpandingCylinder::post_force(int) { apply(true); }

void FixWallExpandingCylinder::apply(bool update_history) {
  const double dt = update->dt;
  if (walls_.opt.cylinder) {
    const double t = static_cast<double>(update->ntimestep - step0_) * dt;
    radius_ = current_radius(t);
    wall_speed_ = ivar_ >= 0 ? fd_.update(radius_, dt, update_history) : walls_.opt.rate;
  }
  tally_.reset_elastic();
  sums_ = collapse::contact::WallStepSums();
  const collapse::contact::ParticleArrays p{atom->nlocal, atom->x, atom->v, atom->omega,
                                            atom->f, atom->torque, atom->radius, atom->rmass,
                                            atom->mask, groupbit, shear_};
  const Pass pass = near_wall_pass(update_history);
  if (walls_.opt.tallies) {
    walls_.contacts(p, radius_, wall_speed_, dt, update_history, tally_, sums_, work_, near_, pass);
  } else {
    collapse::contact::NoTally none;
    walls_.contacts(p, radius_, wall_speed_, dt, update_history, none, sums_, work_, near_, pass);
  }
}

// The wall visits only the grains near it (ExpandingCylinderWalls::contacts)
// when the engine's neighbour rule bounds every grain's motion between two
// builds by half the skin (every step checked, no delay, the distance
// check on) and the cylinder does not close in (a fixed rate >= 0). The
// list is made anew whenever the engine has rebuilt its neighbour lists
// (the steps on which grains may also have been sorted, exchanged,
// inserted or deleted), and on every setup pass.
FixWallExpandingCylinder::Pass FixWallExpandingCylinder::near_wall_pass(bool update_history) {
  const collapse::contact::WallOptions& o = walls_.opt;
  const bool bounded_motion = neighbor->every == 1 && neighbor->delay == 0 &&
                              neighbor->dist_check == 1 && neighbor->skin > 0;
  const bool opening = !o.cylinder || (o.radius_variable.empty() && o.rate >= 0);
  if (!bounded_motion || !opening) return Pass::all;
  if (update_history && neighbor->lastcall == near_built_ && atom->nlocal == near_nlocal_)
    return Pass::listed;
  near_built_ = neighbor->lastcall;
  near_nlocal_ = atom->nlocal;
  near_.margin = neighbor->skin;
  return Pass::record;
}

collapse::contact::StyleTallies FixWallExpandingCylinder::local_tallies() const {
  collapse::contact::StyleTallies t = collapse::contact::style_tallies(tally_);
  t.wall_work = work_;
  return t;
}

double FixWallExpandingCylinder::compute_scalar() { return compute_vector(2); }

double FixWallExpandingCylinder::compute_vector(int n) {
  if (reduced_step_ != update->ntimestep) {
    double loc[8] = {sums_.radial_force, work_, tally_.friction, tally_.damping(), tally_.elastic,
                     sums_.cylinder_contacts, sums_.base_contacts, sums_.base_force};
    double all[8];
    MPI_Allreduce(loc, all, 8, MPI_DOUBLE, MPI_SUM, world);
    reduced_[0] = radius_;
    for (int q = 0; q < 8; ++q) reduced_[q + 1] = all[q];
    reduced_step_ = update->ntimestep;
  }
  if (n < 0 || n >= collapse::contact::wall_vector::size) return 0.0;
  return reduced_[n];
}

void FixWallExpandingCylinder::grow_arrays(int nmax) {
  memory->grow(shear_, nmax, nhist_, "wall/expanding_cylinder:shear");
}

void FixWallExpandingCylinder::copy_arrays(int i, int j, int) {
  for (int q = 0; q < nhist_; ++q) shear_[j][q] = shear_[i][q];
}

void FixWallExpandingCylinder::set_arrays(int i) {
  for (int q = 0; q < nhist_; ++q) shear_[i][q] = 0.0;
}

int FixWallExpandingCylinder::pack_exchange(int i, double* buf) {
  for (int q = 0; q < nhist_; ++q) buf[q] = shear_[i][q];
  return nhist_;
}

int FixWallExpandingCylinder::unpack_exchange(int nlocal, double* buf) {
  for (int q = 0; q < nhist_; ++q) shear_[nlocal][q] = buf[q];
  return nhist_;
}

}  // namespace LAMMPS_NS
