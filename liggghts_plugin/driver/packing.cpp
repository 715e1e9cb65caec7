// SPDX-License-Identifier: GPL-2.0-or-later
#include "packing.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "atom.h"
#include "common/case.hpp"
#include "common/output_lock.hpp"
#include "contact/energy_budget.hpp"
#include "lammps.h"
#include "update.h"

namespace collapse {
namespace dem {

namespace {

// FNV-1a, 64 bits: a name for a text that is the same on every build and
// machine (std::hash is not promised to be).
std::string fnv1a64_hex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The fingerprint: every variable that changes the packing, the packing
// scripts' text, the procedure's tag, the -var overrides and the engine.
// Not the number of processes: a packing made on one process is the column
// a run on two continues from (packing.json records how many made it).
std::string packing_key(const PackingSetup& s) {
  std::string key;
  for (auto& kv : s.vars)
    if (kv.first != "scripts" && kv.first != "packfile" && kv.first != "wall_speed" &&
        kv.first != "wall_kind" && kv.first != "wall_height" && kv.first != "box_r" &&
        kv.first != "tallies" && kv.first != "volume_limit" && kv.first != "rotres" &&
        kv.first != "mu_r" && kv.first != "eta_r")  // these do not change the packing (rotres_pack does)
      key += kv.first + "=" + kv.second + "\n";
  key += "pack.in=" + fnv1a64_hex(read_text(s.scripts_dir + "/pack.in") + read_text(s.scripts_dir + "/common.in"));
  key += "\nbox_r=" + fmt(s.box_r) + "\n";
  // the packing procedure of this driver (change the tag when it changes)
  key += "procedure=mu_pack search v3, target " + fmt(s.c->dem.porosity) + "\n";
  if (s.c->dem.packing_friction_guess != 0) key += "first try mu_pack=" + fmt(s.c->dem.packing_friction_guess) + "\n";
  for (size_t i = 1; i + 2 < s.args.size(); ++i)  // -var overrides
    if (!strcmp(s.args[i], "-var") || !strcmp(s.args[i], "-v"))
      key += std::string("-var ") + s.args[i + 1] + "=" + s.args[i + 2] + "\n";
  key += "engine=" COLLAPSE_ENGINE "\n";
  return key;
}

int processes() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

// Mean centre height of the spheres (rank-0 data).
double mean_centre_height(const Gathered& g) {
  if (g.n == 0) return 0;
  double z_mean = 0;
  for (size_t k = 0; k < g.n; ++k) z_mean += g.x[3 * k + 2];
  return z_mean / static_cast<double>(g.n);
}

// One packing with friction mu_pack (pair and walls) during the settling.
struct Try {
  double mu, phi, h, t;  // mu_pack, porosity, height, settling time
};

class PackingSearch {
 public:
  explicit PackingSearch(const PackingSetup& s)
      : s_(s), c_(*s.c), me_(rank()), n_packed_(s.c->dem.n_particles),
        packfile_(s.out_dir + "/packing.restart"), tryfile_(s.out_dir + "/packing.try.restart") {}
  Try run();
  void write_json(const std::string& key) const;

 private:
  static constexpr double kTolerance = 0.005;  // |porosity - target| that ends the search

  Try pack_once(double mu_pack, const std::string& file);
  Try attempt(double mu);
  void search_mu(const Try& first);

  const PackingSetup& s_;
  const Case& c_;
  const int me_;
  long n_packed_;
  const std::string packfile_, tryfile_;
  std::vector<Try> tries_;
  double best_err_ = 1e300;
  Try best_{0, 0, 0, 0};
};

// Settles one pouring with friction mu_pack, writes the restart file `file`
// and measures porosity and height.
Try PackingSearch::pack_once(double mu_pack, const std::string& file) {
  const long n = c_.dem.n_particles;
  const double d = c_.dem.d_p, r_i = c_.geometry.r_i;
  const double vp = M_PI / 6 * d * d * d;
  const double t_fall = std::sqrt(2 * s_.ins_zhi / c_.gravity);
  // at rest: E_k + E_rot below this fraction of the collapse's settled threshold
  const double ke_rest_fraction = 0.1;
  Vars v = s_.vars;
  for (auto& kv : v)
    if (kv.first == "mu_pack") kv.second = fmt(mu_pack);
  const std::string log = s_.out_dir + "/log.packing." COLLAPSE_ENGINE;
  enter_stage("packing the column (mu_pack " + fmt(mu_pack) + ")", "dem.d_p, dem.porosity, dem.kn, dem.seed", log);
  Instance L(s_.args, log, v);
  L.file(s_.scripts_dir + "/pack.in");
  const long natoms = L.natoms();
  if (natoms != n && me_ == 0) std::cerr << "warning: inserted " << natoms << " of " << n << " spheres\n";
  n_packed_ = natoms;
  const double dtp = L.lmp->update->dt;
  const long chunk = std::max(1L, static_cast<long>(std::lround(0.01 / dtp)));
  // by t_fall the highest sphere has reached the pile (it falls from
  // ins_zhi); from then on the kinetic energy decides
  const double t_min = t_fall, t_max_pack = std::max(1.0, 40 * t_fall);
  while (true) {
    L.cmd("run " + std::to_string(chunk) + " pre no post no");
    const double ke = L.fv("eb", contact::budget::kinetic) + L.fv("eb", contact::budget::rotational);
    const double t = L.time();
    if ((t > t_min && ke < ke_rest_fraction * c_.run.settle_ke_fraction * c_.dem.potential_energy) ||
        t > t_max_pack)
      break;
  }
  Try t{mu_pack, 0, 0, L.time()};
  L.cmd("write_restart " + file);
  Gathered g = gather(L.lmp);
  double buf[2] = {0, 0};
  if (me_ == 0) {
    buf[1] = 2 * mean_centre_height(g);  // uniform column: mean centre height = h/2
    buf[0] = 1 - g.n * vp / (M_PI * r_i * r_i * buf[1]);
  }
  MPI_Bcast(buf, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  t.phi = buf[0];
  t.h = buf[1];
  return t;
}

// One try; the best so far becomes OUT/packing.restart.
Try PackingSearch::attempt(double mu) {
  const double target = c_.dem.porosity;
  Try t = pack_once(mu, tryfile_);
  tries_.push_back(t);
  if (me_ == 0)
    std::cerr << COLLAPSE_PROGRAM ": packing with mu_pack " << mu << ": porosity " << t.phi << " (target "
              << target << ")\n";
  const double err = std::fabs(t.phi - target);
  if (err < best_err_) {
    best_err_ = err;
    best_ = t;
    if (me_ == 0) std::rename(tryfile_.c_str(), packfile_.c_str());
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return t;
}

// The packing friction is the control: mu_pack = 0 gives the densest
// column this pouring makes; friction during the settling loosens it.
// From the first try `first` (at dem.packing_friction_guess): too dense,
// more friction, too loose, less; the first step from the slope
// d(porosity)/d(mu_pack) ~ 0.3 measured near 0 on the demo and stability
// columns, then secant steps through the last two tries until the target
// is bracketed, regula falsi (Illinois) after, until |porosity - target| <=
// kTolerance; mu_pack stays in [0, mu_max] (mu_pack = 0 is as dense as it
// gets). Every try starts from the same insertion (same seeds), so the
// result is reproducible.
void PackingSearch::search_mu(const Try& first) {
  const double target = c_.dem.porosity;
  const double mu_max = 0.5;
  const int max_tries = 6;
  const bool dense = first.phi < target;
  Try lo = dense ? first : Try{-1, 0, 0, 0}, hi = dense ? Try{-1, 0, 0, 0} : first;
  double mu = dense ? std::min(mu_max, std::max(0.01, first.mu + (target - first.phi) / 0.3))
                    : std::max(0.0, first.mu + (target - first.phi) / 0.3);
  int side = 0;
  double flo = lo.phi - target, fhi = hi.phi - target;
  while (static_cast<int>(tries_.size()) < max_tries && best_err_ > kTolerance) {
    Try t = attempt(mu);
    const double ft = t.phi - target;
    const bool bracketed = (lo.mu >= 0 || ft < 0) && (hi.mu >= 0 || ft > 0);
    if (!bracketed) {
      // one side only: secant through the last two tries
      const Try& q = tries_[tries_.size() - 2];
      const double slope = (t.phi - q.phi) / (t.mu - q.mu);
      if (ft < 0) {
        lo = t;
        flo = ft;
        if (t.mu >= mu_max) break;
        mu = slope > 0.05 ? t.mu + (target - t.phi) / slope : 2 * t.mu;
        mu = std::min(mu_max, std::max(mu, 1.1 * t.mu));
      } else {
        hi = t;
        fhi = ft;
        if (t.mu <= 0) break;
        mu = slope > 0.05 ? t.mu + (target - t.phi) / slope : 0.5 * t.mu;
        mu = std::max(0.0, std::min(mu, 0.9 * t.mu));
      }
      continue;
    }
    if (lo.mu < 0 || hi.mu < 0) {  // this try brackets the target first
      if (ft < 0) {
        lo = t;
        flo = ft;
      } else {
        hi = t;
        fhi = ft;
      }
    } else if (ft < 0) {
      lo = t;
      flo = ft;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = t;
      fhi = ft;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
    mu = (lo.mu * fhi - hi.mu * flo) / (fhi - flo);
    const double w = hi.mu - lo.mu;
    mu = std::min(std::max(mu, lo.mu + 0.05 * w), hi.mu - 0.05 * w);
  }
}

// The search, or one packing when the command line fixes the friction
// (-var mu_pack MU). Returns the best try.
Try PackingSearch::run() {
  if (me_ == 0) std::cerr << COLLAPSE_PROGRAM ": packing " << c_.dem.n_particles << " spheres\n";
  std::string mu_text;
  if (user_var(s_.args, "mu_pack", &mu_text)) {
    attempt(atof(mu_text.c_str()));
  } else {
    const Try a = attempt(c_.dem.packing_friction_guess);
    const double miss = a.phi - c_.dem.porosity;
    if (miss < -kTolerance || (miss > kTolerance && a.mu > 0)) search_mu(a);
  }
  if (me_ == 0) std::remove(tryfile_.c_str());
  return best_;
}

// Rank 0: OUT/packing.key and OUT/packing.json.
void PackingSearch::write_json(const std::string& key) const {
  const double target = c_.dem.porosity, h_i = c_.geometry.h_i;
  if (best_err_ > 0.01)
    std::cerr << "warning: packing porosity " << best_.phi << " is not within 0.01 of the target " << target
              << "\n";
  std::ofstream(s_.out_dir + "/packing.key") << key;
  std::ofstream js(s_.out_dir + "/packing.json");
  js << "{\"particles\": " << n_packed_ << ", \"porosity\": " << fmt(best_.phi)
     << ", \"height\": " << fmt(best_.h) << ", \"h_i\": " << fmt(h_i) << ", \"target_porosity\": " << fmt(target)
     << ", \"mu_pack\": " << fmt(best_.mu) << ", \"settle_time\": " << fmt(best_.t)
     << ", \"seed\": " << c_.dem.seed << ", \"processes\": " << processes() << ", \"tries\": [";
  for (size_t i = 0; i < tries_.size(); ++i)
    js << (i ? ", " : "") << "{\"mu_pack\": " << fmt(tries_[i].mu) << ", \"porosity\": " << fmt(tries_[i].phi)
       << "}";
  js << "]}\n";
  std::cerr << COLLAPSE_PROGRAM ": packing done: " << n_packed_ << " spheres, porosity " << best_.phi
            << " (target " << target << ", mu_pack " << best_.mu << "), height " << best_.h << " m (h_i " << h_i
            << " m)\n";
}

// Rank 0: porosity and height from OUT/packing.json.
Packing read_packing_json(const std::string& out_dir) {
  std::string js = read_text(out_dir + "/packing.json");
  auto num = [&](const char* k) {
    size_t pos = js.find(std::string("\"") + k + "\": ");
    return pos == std::string::npos ? 0.0 : atof(js.c_str() + pos + strlen(k) + 4);
  };
  Packing pk;
  pk.porosity = num("porosity");
  pk.height = num("height");
  return pk;
}

// The three files of a packing, in OUT and in a store entry.
const char* const kPackingFiles[] = {"packing.restart", "packing.json", "packing.key"};

// One entry of the packing store (rank 0 only): DIR/<engine>-<hash of the key>.
class StoreEntry {
 public:
  StoreEntry(const std::string& store, const std::string& key)
      : key_(key), path_(store + "/" COLLAPSE_ENGINE "-" + fnv1a64_hex(key)) {}
  const std::string& path() const { return path_; }

  // Takes the entry's lock, waiting while another run makes this packing.
  // false (with a warning) when the store cannot be used at all.
  bool lock() {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(fs::path(path_).parent_path(), ec);
    bool said = false;
    while (true) {
      try {
        lock_ = std::make_unique<OutputLock>(path_);
        return true;
      } catch (const OutputLocked& e) {
        if (!said) std::cerr << COLLAPSE_PROGRAM ": waiting for the packing store: " << e.what() << "\n";
        said = true;
        std::this_thread::sleep_for(std::chrono::seconds(2));
      } catch (const std::exception& e) {
        std::cerr << "warning: packing store not used: " << e.what() << "\n";
        return false;
      }
    }
  }
  void unlock() { lock_.reset(); }

  // The entry holds this fingerprint's packing.
  bool holds() const {
    for (const char* f : kPackingFiles)
      if (!file_exists(path_ + "/" + f)) return false;
    return read_text(path_ + "/packing.key") == key_;
  }

  // Copies the entry into `out_dir`; false when a copy failed.
  bool copy_to(const std::string& out_dir) const {
    namespace fs = std::filesystem;
    std::error_code ec;
    for (const char* f : kPackingFiles) {
      fs::copy_file(path_ + "/" + f, out_dir + "/" + f, fs::copy_options::overwrite_existing, ec);
      if (ec) {
        std::cerr << "warning: packing store: copying " << path_ << "/" << f << " to " << out_dir << ": "
                  << ec.message() << "; packing anew\n";
        return false;
      }
    }
    return true;
  }

  // Stores OUT's packing: copied under a temporary name, then renamed into
  // place, so that the entry is complete or absent.
  void store_from(const std::string& out_dir) const {
    namespace fs = std::filesystem;
    std::error_code ec;
    const std::string tmp = path_ + ".part";
    fs::remove_all(tmp, ec);
    fs::create_directories(tmp, ec);
    for (const char* f : kPackingFiles)
      if (!ec) fs::copy_file(out_dir + "/" + f, tmp + "/" + f, fs::copy_options::overwrite_existing, ec);
    if (!ec) fs::remove_all(path_, ec);  // an entry of another key under this name (not expected)
    if (!ec) fs::rename(tmp, path_, ec);
    if (ec) {
      std::cerr << "warning: packing store: " << path_ << " not written (" << ec.message()
                << "); the run goes on with its own packing\n";
      fs::remove_all(tmp, ec);
      return;
    }
    std::cerr << COLLAPSE_PROGRAM ": stored the packing as " << path_ << "\n";
  }

 private:
  std::string key_, path_;
  std::unique_ptr<OutputLock> lock_;
};

// Packs the column (the porosity search) and writes OUT's files.
Packing make_packing(const PackingSetup& s, const std::string& key) {
  PackingSearch search(s);
  const Try best = search.run();
  if (rank() == 0) search.write_json(key);
  return Packing{best.phi, best.h};
}

}  // namespace

Packing obtain_packing(const PackingSetup& s, bool resume) {
  const int me = rank();
  const std::string key = packing_key(s);
  int reuse = 0;
  if (me == 0) reuse = file_exists(s.out_dir + "/packing.restart") && read_text(s.out_dir + "/packing.key") == key;
  MPI_Bcast(&reuse, 1, MPI_INT, 0, MPI_COMM_WORLD);
  // -var packfile FILE: a packing made elsewhere (for instance by the other
  // engine, converted through a data file): no packing here; its porosity
  // and height are read from OUT/packing.json if there is one.
  const bool packing_given = user_var(s.args, "packfile");
  if (packing_given || resume) reuse = 1;

  // not in OUT: from the store, or made and stored
  std::unique_ptr<StoreEntry> entry;
  if (!reuse && !s.store.empty() && me == 0) {
    entry = std::make_unique<StoreEntry>(s.store, key);
    if (!entry->lock()) entry.reset();
    if (entry && entry->holds() && entry->copy_to(s.out_dir)) {
      std::cerr << COLLAPSE_PROGRAM ": packing from the store: " << entry->path() << "\n";
      reuse = 2;
      entry.reset();
    }
  }
  MPI_Bcast(&reuse, 1, MPI_INT, 0, MPI_COMM_WORLD);

  Packing pk;
  if (!reuse) {
    pk = make_packing(s, key);
    if (entry) entry->store_from(s.out_dir);
    entry.reset();
  } else if (me == 0) {
    if (reuse == 1 && !resume && !packing_given) {
      std::cerr << COLLAPSE_PROGRAM ": reusing " << s.out_dir << "/packing.restart\n";
      // a packing made before the store was used: stored for the next run
      if (!s.store.empty()) {
        StoreEntry e(s.store, key);
        if (e.lock() && !e.holds()) e.store_from(s.out_dir);
      }
    }
    pk = read_packing_json(s.out_dir);
  }
  MPI_Bcast(&pk.porosity, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  MPI_Bcast(&pk.height, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return pk;
}

}  // namespace dem
}  // namespace collapse
