// SPDX-License-Identifier: GPL-2.0-or-later
//
// HDF5 writer of the shared output schema (docs/output_schema.md), with an
// XDMF companion for ParaView. Plain HDF5 C API; every public call that
// writes ends with a flush, so a killed run leaves a readable file.
#include "common/output.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "common/case.hpp"
#include "common/disk_space.hpp"

namespace collapse {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::running: return "running";
    case RunStatus::completed: return "completed";
    case RunStatus::diverged: return "diverged";
    case RunStatus::interrupted: return "interrupted";
    case RunStatus::failed: return "failed";
  }
  return "unknown";
}

const std::vector<std::string>& standard_series_names() {
  static const std::vector<std::string> n = {"time",
                                             "potential_energy",
                                             "kinetic_energy",
                                             "rotational_energy",
                                             "elastic_energy",
                                             "dissipated_friction",
                                             "dissipated_damping",
                                             "dissipated_rotational_resistance",
                                             "wall_work",
                                             "wall_radius"};
  return n;
}

namespace {

void check(herr_t e, const char* what) {
  if (e < 0) throw std::runtime_error(std::string("HDF5 error: ") + what);
}
hid_t check_id(hid_t id, const char* what) {
  if (id < 0) throw std::runtime_error(std::string("HDF5 error: ") + what);
  return id;
}

void attr_delete_if_exists(hid_t loc, const char* name) {
  if (H5Aexists(loc, name) > 0) check(H5Adelete(loc, name), name);
}

void write_attr_string(hid_t loc, const std::string& name, const std::string& value) {
  attr_delete_if_exists(loc, name.c_str());
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = check_id(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), name.c_str());
  const char* p = value.c_str();
  check(H5Awrite(a, type, &p), name.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

void write_attr_string_array(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  attr_delete_if_exists(loc, name.c_str());
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hsize_t n = values.size();
  hid_t space = H5Screate_simple(1, &n, nullptr);
  hid_t a = check_id(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), name.c_str());
  std::vector<const char*> ptrs;
  for (auto& v : values) ptrs.push_back(v.c_str());
  if (n > 0) check(H5Awrite(a, type, ptrs.data()), name.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

template <class T>
void write_attr_scalar(hid_t loc, const std::string& name, T value, hid_t memtype, hid_t filetype) {
  attr_delete_if_exists(loc, name.c_str());
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = check_id(H5Acreate2(loc, name.c_str(), filetype, space, H5P_DEFAULT, H5P_DEFAULT), name.c_str());
  check(H5Awrite(a, memtype, &value), name.c_str());
  H5Aclose(a);
  H5Sclose(space);
}

void write_attr_double(hid_t loc, const std::string& name, double v) {
  write_attr_scalar(loc, name, v, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
}
void write_attr_int(hid_t loc, const std::string& name, long long v) {
  write_attr_scalar(loc, name, v, H5T_NATIVE_LLONG, H5T_STD_I64LE);
}

hid_t create_series_dataset(hid_t group, const std::string& name) {
  hsize_t dims = 0, maxdims = H5S_UNLIMITED, chunk = 256;
  hid_t space = H5Screate_simple(1, &dims, &maxdims);
  hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(plist, 1, &chunk);
  hid_t d = check_id(H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT),
                     name.c_str());
  H5Pclose(plist);
  H5Sclose(space);
  return d;
}

std::string frame_name(int i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", i);
  return buf;
}

struct FrameInfo {
  double time;
  std::size_t n;
  std::vector<std::pair<std::string, int>> fields;  // name, components (incl. velocity)
};

}  // namespace

struct OutputWriter::Impl {
  std::string path;
  std::string pending;  // where the file is written until its first frame moves it to `path`
  hid_t file = -1;
  hid_t series = -1;
  std::vector<std::string> names;  // standard then extras
  std::vector<hid_t> datasets;
  std::size_t rows = 0;
  std::vector<FrameInfo> frames;

  ~Impl() {
    for (hid_t d : datasets)
      if (d >= 0) H5Dclose(d);
    if (series >= 0) H5Gclose(series);
    if (file >= 0) {
      H5Fflush(file, H5F_SCOPE_GLOBAL);
      H5Fclose(file);
    }
  }
  void flush() { check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush"); }

  // The XDMF companion, rewritten in full (to a temporary, then renamed).
  void write_xdmf() {
    const std::string h5name = std::filesystem::path(path).filename().string();
    std::ostringstream x;
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const FrameInfo& f = frames[i];
      const std::string g = "/frames/" + frame_name(static_cast<int>(i));
      x << "   <Grid Name=\"frame" << i << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << f.time << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << f.n << "\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n"
        << "     <DataItem Dimensions=\"" << f.n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        << h5name << ":" << g << "/position</DataItem>\n    </Geometry>\n";
      for (const auto& [name, comps] : f.fields) {
        const char* type = comps == 1 ? "Scalar" : comps == 3 ? "Vector" : comps == 6 ? "Tensor6" : "Matrix";
        x << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"Node\">\n"
          << "     <DataItem Dimensions=\"" << f.n;
        if (comps > 1) x << " " << comps;
        x << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5name << ":" << g << "/" << name
          << "</DataItem>\n    </Attribute>\n";
      }
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
    const std::string xdmf = path + ".xdmf", tmp = xdmf + ".tmp";
    {
      std::ofstream o(tmp);
      o << x.str();
    }
    std::filesystem::rename(tmp, xdmf);
  }
};

OutputWriter::OutputWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

OutputWriter::OutputWriter(const std::string& path, const std::string& solver, const Case& c,
                           const std::vector<std::string>& unavailable, const std::vector<std::string>& extra_series)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  m.pending = path + ".part";
  // the root attributes hold the case twice (TOML and JSON)
  require_space(m.pending, 4 * (c.resolved_toml().size() + c.resolved_json().size()) + (256u << 10));
  m.file = H5Fcreate(m.pending.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (m.file < 0) throw std::runtime_error("cannot create output file " + m.pending);
  write_attr_string(m.file, "solver", solver);
  write_attr_string(m.file, "case_name", c.name);
  write_attr_string(m.file, "case_toml", c.resolved_toml());
  write_attr_string(m.file, "case_json", c.resolved_json());
  write_attr_string(m.file, "case_source", c.source_path);
  write_attr_string(m.file, "code_version", code_version());
  write_attr_string(m.file, "schema_version", "1");
  write_attr_string(m.file, "status", "running");
  write_attr_double(m.file, "wall_clock_seconds", 0.0);
  write_attr_int(m.file, "steps", 0);
  write_attr_int(m.file, "particles", 0);

  m.series = check_id(H5Gcreate2(m.file, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "series");
  for (const auto& u : unavailable) {
    const auto& std_names = standard_series_names();
    if (std::find(std_names.begin(), std_names.end(), u) == std_names.end())
      throw std::invalid_argument("OutputWriter: '" + u + "' is not a standard series name");
  }
  write_attr_string_array(m.series, "unavailable", unavailable);
  write_attr_string_array(m.series, "extras", extra_series);
  m.names = standard_series_names();
  m.names.insert(m.names.end(), extra_series.begin(), extra_series.end());
  for (const auto& n : m.names) m.datasets.push_back(create_series_dataset(m.series, n));
  hid_t fr = check_id(H5Gcreate2(m.file, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "frames");
  H5Gclose(fr);
  m.flush();
}

namespace {

// The names of the extra series recorded at creation (attribute `extras`).
std::vector<std::string> read_extras_names(hid_t series) {
  std::vector<std::string> names;
  hid_t a = H5Aopen(series, "extras", H5P_DEFAULT);
  hid_t space = H5Aget_space(a);
  hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n > 0) {
    std::vector<char*> buf(static_cast<std::size_t>(n));
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    check(H5Aread(a, type, buf.data()), "extras");
    for (char* s : buf) names.emplace_back(s);
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, buf.data());
    H5Tclose(type);
  }
  H5Sclose(space);
  H5Aclose(a);
  return names;
}

// A frame's time, particle count and fields (the XDMF companion's entry).
FrameInfo read_frame_info(hid_t fr, const std::string& name) {
  hid_t g = H5Gopen2(fr, name.c_str(), H5P_DEFAULT);
  FrameInfo info{};
  hid_t a = H5Aopen(g, "time", H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_DOUBLE, &info.time);
  H5Aclose(a);
  hid_t d = H5Dopen2(g, "position", H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  hsize_t dd[2] = {0, 0};
  H5Sget_simple_extent_dims(sp, dd, nullptr);
  info.n = dd[0];
  H5Sclose(sp);
  H5Dclose(d);
  H5G_info_t gi;
  H5Gget_info(g, &gi);
  for (hsize_t k = 0; k < gi.nlinks; ++k) {
    char lname[256];
    H5Lget_name_by_idx(g, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, k, lname, sizeof lname, H5P_DEFAULT);
    if (std::string(lname) == "position") continue;
    hid_t fd = H5Dopen2(g, lname, H5P_DEFAULT);
    hid_t fs = H5Dget_space(fd);
    hsize_t fdims[2] = {0, 1};
    int rank = H5Sget_simple_extent_dims(fs, fdims, nullptr);
    info.fields.emplace_back(lname, rank == 1 ? 1 : static_cast<int>(fdims[1]));
    H5Sclose(fs);
    H5Dclose(fd);
  }
  H5Gclose(g);
  return info;
}

}  // namespace

std::unique_ptr<OutputWriter> OutputWriter::reopen(const std::string& path, std::size_t keep_rows, int keep_frames) {
  auto m = std::make_unique<Impl>();
  m->path = path;
  m->file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (m->file < 0) throw std::runtime_error("cannot reopen output file " + path);
  m->series = check_id(H5Gopen2(m->file, "series", H5P_DEFAULT), "series");
  // Standard names, then the extras recorded at creation.
  m->names = standard_series_names();
  for (auto& n : read_extras_names(m->series)) m->names.push_back(std::move(n));
  for (const auto& n : m->names) {
    hid_t d = check_id(H5Dopen2(m->series, n.c_str(), H5P_DEFAULT), n.c_str());
    hid_t space = H5Dget_space(d);
    hsize_t dims = 0;
    H5Sget_simple_extent_dims(space, &dims, nullptr);
    H5Sclose(space);
    if (dims < keep_rows)
      throw std::runtime_error("cannot resume " + path + ": series '" + n + "' has " + std::to_string(dims) +
                               " rows, the checkpoint needs " + std::to_string(keep_rows));
    hsize_t keep = keep_rows;
    check(H5Dset_extent(d, &keep), "truncate series");
    m->datasets.push_back(d);
  }
  m->rows = keep_rows;
  // Frames: keep the first keep_frames, rebuild their XDMF info, drop the rest.
  hid_t fr = check_id(H5Gopen2(m->file, "frames", H5P_DEFAULT), "frames");
  for (int i = 0;; ++i) {
    std::string name = frame_name(i);
    if (H5Lexists(fr, name.c_str(), H5P_DEFAULT) <= 0) break;
    if (i >= keep_frames) {
      check(H5Ldelete(fr, name.c_str(), H5P_DEFAULT), "drop frame");
      continue;
    }
    FrameInfo info = read_frame_info(fr, name);
    m->frames.push_back(std::move(info));
  }
  H5Gclose(fr);
  write_attr_string(m->file, "status", "running");
  m->flush();
  m->write_xdmf();
  return std::unique_ptr<OutputWriter>(new OutputWriter(std::move(m)));
}

OutputWriter::~OutputWriter() = default;

std::uint64_t OutputWriter::frame_bytes(std::size_t n, int doubles) {
  // the data, and the group, datasets and XDMF companion around it
  return static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(doubles) * 8u + (64u << 10);
}

void OutputWriter::require_room(std::uint64_t bytes) {
  Impl& m = *impl_;
  try {
    require_space(m.pending.empty() ? m.path : m.pending, bytes);
  } catch (const NoSpace& e) {
    // within the reserve: the file says why it stopped
    write_attr_string(m.file, "status", to_string(RunStatus::failed));
    write_attr_string(m.file, "status_message", std::string("no space: ") + e.what());
    m.flush();
    throw;
  }
}

void OutputWriter::append_series(const SeriesRow& r, const std::vector<double>& extras) {
  Impl& m = *impl_;
  require_room(m.names.size() * 8u * 2u + (16u << 10));
  const std::size_t n_std = standard_series_names().size();
  if (extras.size() != m.names.size() - n_std)
    throw std::invalid_argument("OutputWriter::append_series: expected " + std::to_string(m.names.size() - n_std) +
                                " extra values, got " + std::to_string(extras.size()));
  const double std_vals[] = {r.time,
                             r.potential_energy,
                             r.kinetic_energy,
                             r.rotational_energy,
                             r.elastic_energy,
                             r.dissipated_friction,
                             r.dissipated_damping,
                             r.dissipated_rotational_resistance,
                             r.wall_work,
                             r.wall_radius};
  static_assert(sizeof(std_vals) / sizeof(double) == 10, "SeriesRow and standard_series_names disagree");
  hsize_t newsize = m.rows + 1, start = m.rows, count = 1;
  hid_t mem = H5Screate_simple(1, &count, nullptr);
  for (std::size_t i = 0; i < m.names.size(); ++i) {
    const double v = i < n_std ? std_vals[i] : extras[i - n_std];
    hid_t d = m.datasets[i];
    check(H5Dset_extent(d, &newsize), "extend series");
    hid_t fs = H5Dget_space(d);
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, nullptr, &count, nullptr);
    check(H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, fs, H5P_DEFAULT, &v), "write series");
    H5Sclose(fs);
  }
  H5Sclose(mem);
  m.rows += 1;
  m.flush();
}

int OutputWriter::write_frame(double time, long step, std::size_t n, const double* position, const double* velocity,
                              const std::vector<FrameField>& fields) {
  Impl& m = *impl_;
  {
    int doubles = 6;
    for (const auto& f : fields) doubles += f.components;
    require_room(frame_bytes(n, doubles));
  }
  const int index = static_cast<int>(m.frames.size());
  const std::string name = "/frames/" + frame_name(index);
  hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  hid_t g = check_id(H5Gcreate2(m.file, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), "frame group");
  H5Pclose(gcpl);
  write_attr_double(g, "time", time);
  write_attr_int(g, "step", step);
  auto write_ds = [&](const std::string& dname, int comps, const double* data) {
    hsize_t dims[2] = {static_cast<hsize_t>(n), static_cast<hsize_t>(comps)};
    hid_t space = H5Screate_simple(comps == 1 ? 1 : 2, dims, nullptr);
    hid_t d = check_id(H5Dcreate2(g, dname.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       dname.c_str());
    if (n > 0) check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), dname.c_str());
    if (comps == 6) write_attr_string(d, "components", "xx,yy,zz,xy,xz,yz");
    H5Dclose(d);
    H5Sclose(space);
  };
  FrameInfo info{time, n, {}};
  write_ds("position", 3, position);
  write_ds("velocity", 3, velocity);
  info.fields.emplace_back("velocity", 3);
  for (const auto& f : fields) {
    write_ds(f.name, f.components, f.data);
    info.fields.emplace_back(f.name, f.components);
  }
  H5Gclose(g);
  m.frames.push_back(std::move(info));
  m.flush();
  if (!m.pending.empty()) {  // the new run has its first frame: now it replaces what was there
    std::filesystem::rename(m.pending, m.path);
    m.pending.clear();
  }
  m.write_xdmf();
  return index;
}

void OutputWriter::update_progress(long steps, long particles, double wall_clock_seconds) {
  Impl& m = *impl_;
  write_attr_int(m.file, "steps", steps);
  write_attr_int(m.file, "particles", particles);
  write_attr_double(m.file, "wall_clock_seconds", wall_clock_seconds);
  m.flush();
}

void OutputWriter::set_status(RunStatus s, const std::string& message) {
  Impl& m = *impl_;
  write_attr_string(m.file, "status", to_string(s));
  write_attr_string(m.file, "status_message", message);
  m.flush();
}

void OutputWriter::set_attribute(const std::string& name, double value) {
  write_attr_double(impl_->file, name, value);
  impl_->flush();
}
void OutputWriter::set_attribute(const std::string& name, const std::string& value) {
  write_attr_string(impl_->file, name, value);
  impl_->flush();
}

const std::string& OutputWriter::path() const { return impl_->path; }

namespace {

// A string attribute of the root group ("" when absent or not a string).
std::string read_root_string(hid_t file, const char* name) {
  if (H5Aexists(file, name) <= 0) return "";
  hid_t a = H5Aopen(file, name, H5P_DEFAULT);
  hid_t ftype = H5Aget_type(a);
  std::string out;
  if (H5Tget_class(ftype) == H5T_STRING) {
    hid_t mtype = H5Tcopy(H5T_C_S1);
    H5Tset_cset(mtype, H5Tget_cset(ftype));  // HDF5 does not convert between character sets
    if (H5Tis_variable_str(ftype) > 0) {
      H5Tset_size(mtype, H5T_VARIABLE);
      char* p = nullptr;
      if (H5Aread(a, mtype, &p) >= 0 && p) {
        out = p;
        H5free_memory(p);
      }
    } else {
      std::vector<char> buf(H5Tget_size(ftype) + 1, '\0');
      H5Tset_size(mtype, buf.size());
      if (H5Aread(a, mtype, buf.data()) >= 0) out = buf.data();
    }
    H5Tclose(mtype);
  }
  H5Tclose(ftype);
  H5Aclose(a);
  return out;
}

// The first key (flattened, warnings aside) whose resolved value differs, as
// "KEY = THERE there, HERE here".
std::string first_difference(const Case& there, const Case& here) {
  const auto a = nlohmann::json::parse(there.resolved_json()).flatten();
  const auto b = nlohmann::json::parse(here.resolved_json()).flatten();
  for (const bool derived : {false, true})  // the case keys first, then what they imply
    for (auto it = b.begin(); it != b.end(); ++it) {
      const std::string& k = it.key();
      if ((k.rfind("/derived", 0) == 0) != derived) continue;
      if (k.rfind("/warnings", 0) == 0 || k == "/name" || k == "/description") continue;
      auto jt = a.find(k);
      if (jt == a.end() || *jt != *it) {
        std::string key = k.substr(1);
        std::replace(key.begin(), key.end(), '/', '.');
        return key + " = " + (jt == a.end() ? std::string("(absent)") : jt->dump()) + " there, " + it->dump() + " here";
      }
    }
  return "";
}

}  // namespace

std::string overwrite_refusal(const std::string& path, const Case& c) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return "";
  const std::string hint = ": refusing to overwrite it (--overwrite replaces it)";
  if (!std::filesystem::is_regular_file(path, ec)) return path + " is not a regular file" + hint;
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &func, &data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t file = H5Fis_hdf5(path.c_str()) > 0 ? H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
  std::string status, stored;
  if (file >= 0) {
    status = read_root_string(file, "status");
    stored = read_root_string(file, "case_toml");
    H5Fclose(file);
  }
  H5Eset_auto2(H5E_DEFAULT, func, data);
  if (status.empty() || stored.empty()) return path + " exists and is not the output of a run" + hint;
  if (status != "completed") return "";  // an unfinished run of any case may be replaced
  try {
    const Case there = load_case_text(stored, path + " (its case_toml)");
    if (there.resolved_toml() == c.resolved_toml()) return "";
    std::string diff = first_difference(there, c);
    return path + " holds the completed run of another case ('" + there.name + "'" +
           (diff.empty() ? std::string("") : "; " + diff) + ")" + hint;
  } catch (const CaseError& e) {
    return path + " holds the completed run of a case this version cannot read (" + e.what() + ")" + hint;
  }
}
std::size_t OutputWriter::series_rows() const { return impl_->rows; }
int OutputWriter::frames() const { return static_cast<int>(impl_->frames.size()); }

}  // namespace collapse
