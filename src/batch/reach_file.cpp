// The reachability map file: HDF5 through its C API (Debian's libhdf5, private to this
// library). Written without object time stamps, so the same map gives the same bytes.

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "cyclik/batch/reach_map.hpp"
#include "cyclik/kinematics/error.hpp"

namespace cyclik::batch {
namespace {

/// An HDF5 identifier closed on scope exit.
class Id {
 public:
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Id() {
    if (id_ >= 0) close_(id_);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// The attributes of ReachMapInfo, by type, in the order written.
struct StringField {
  const char* name;
  std::string ReachMapInfo::*member;
};
const StringField kStringFields[] = {
    {"library_version", &ReachMapInfo::library_version}, {"robot", &ReachMapInfo::robot},
    {"urdf", &ReachMapInfo::urdf}, {"urdf_digest", &ReachMapInfo::urdf_digest},
    {"base_link", &ReachMapInfo::base_link}, {"tip_link", &ReachMapInfo::tip_link},
    {"scene", &ReachMapInfo::scene}, {"scene_digest", &ReachMapInfo::scene_digest}};
struct IntField {
  const char* name;
  int ReachMapInfo::*member;
};
const IntField kIntFields[] = {{"directions", &ReachMapInfo::directions},
                               {"rolls", &ReachMapInfo::rolls},
                               {"attempts", &ReachMapInfo::attempts}};
struct RealField {
  const char* name;
  double ReachMapInfo::*member;
};
const RealField kRealFields[] = {{"position_tolerance", &ReachMapInfo::position_tolerance},
                                 {"orientation_tolerance", &ReachMapInfo::orientation_tolerance},
                                 {"reach_radius", &ReachMapInfo::reach_radius}};
struct FlagField {
  const char* name;
  bool ReachMapInfo::*member;
};
const FlagField kFlagFields[] = {{"self_collision", &ReachMapInfo::self_collision},
                                 {"world_collision", &ReachMapInfo::world_collision}};
struct CountField {
  const char* name;
  std::int64_t ReachMapInfo::*member;
};
const CountField kCountFields[] = {{"poses", &ReachMapInfo::poses},
                                   {"rejected_by_voxel", &ReachMapInfo::rejected_by_voxel},
                                   {"rejected_by_pose", &ReachMapInfo::rejected_by_pose},
                                   {"solves", &ReachMapInfo::solves},
                                   {"reached_poses", &ReachMapInfo::reached_poses},
                                   {"ik_attempts", &ReachMapInfo::ik_attempts}};

/// HDF5 prints its error stack to stderr by default; cyclik reports errors as exceptions.
void silenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// ---- writing ----------------------------------------------------------------------------

class MapWriter {
 public:
  MapWriter(hid_t file, std::string path) : file_(file), path_(std::move(path)) {}

  void check(herr_t status, const std::string& what) const {
    if (status < 0) throw Error(path_, what, "cannot be written (HDF5 error)");
  }

  void string(const char* name, const std::string& value) {
    Id type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), std::max<size_t>(1, value.size()));
    H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id attribute(H5Acreate2(file_, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
    std::string padded = value;
    padded.resize(std::max<size_t>(1, value.size()), '\0');
    check(attribute.ok() ? H5Awrite(attribute.get(), type.get(), padded.data()) : -1, name);
  }

  void numbers(const char* name, hid_t file_type, hid_t memory_type, const void* data,
               hsize_t count) {
    Id space(count == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr),
             H5Sclose);
    Id attribute(H5Acreate2(file_, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
    check(attribute.ok() ? H5Awrite(attribute.get(), memory_type, data) : -1, name);
  }
  void real(const char* name, double x) { numbers(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &x, 0); }
  void integer(const char* name, std::int64_t x) {
    numbers(name, H5T_STD_I64LE, H5T_NATIVE_INT64, &x, 0);
  }
  void vector3(const char* name, const Vector3d& v) {
    const double x[3] = {v.x(), v.y(), v.z()};
    numbers(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, x, 3);
  }

  /// A dataset of `dims`; 3-D and 4-D ones chunked by x-planes and deflated (zlib is
  /// deterministic: the same data, the same bytes).
  void dataset(const char* name, hid_t file_type, hid_t memory_type,
               const std::vector<hsize_t>& dims, const void* data) {
    Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    check(H5Pset_obj_track_times(dcpl.get(), 0), name);
    if (dims.size() >= 3) {
      std::vector<hsize_t> chunk = dims;
      chunk[0] = 1;
      check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), name);
      check(H5Pset_deflate(dcpl.get(), 4), name);
    }
    Id dataset(H5Dcreate2(file_, name, file_type, space.get(), H5P_DEFAULT, dcpl.get(),
                          H5P_DEFAULT),
               H5Dclose);
    check(dataset.ok() ? H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                  data)
                       : -1,
          name);
  }

 private:
  hid_t file_;
  std::string path_;
};

void checkSizes(const ReachMap& map, const std::string& path) {
  const auto voxels = static_cast<size_t>(map.grid.voxelCount());
  const auto bad = [&](const char* what, size_t have, size_t want) {
    throw Error(path, what,
                "has " + std::to_string(have) + " values, the grid " + std::to_string(want));
  };
  if (map.count.size() != voxels) bad("count", map.count.size(), voxels);
  if (map.fraction.size() != voxels) bad("fraction", map.fraction.size(), voxels);
  if (map.manipulability_mean.size() != voxels) {
    bad("manipulability_mean", map.manipulability_mean.size(), voxels);
  }
  if (map.manipulability_max.size() != voxels) {
    bad("manipulability_max", map.manipulability_max.size(), voxels);
  }
  if (map.orientations.empty()) throw Error(path, "orientations", "the map has no orientations");
  const size_t bits = voxels * static_cast<size_t>(map.reachedBytesPerVoxel());
  if (!map.reached.empty() && map.reached.size() != bits) bad("reached", map.reached.size(), bits);
}

// ---- reading ----------------------------------------------------------------------------

class MapReader {
 public:
  MapReader(hid_t file, std::string path) : file_(file), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& element, const std::string& message) const {
    throw Error(path_, element, message);
  }

  bool has(const char* name) const { return H5Aexists(file_, name) > 0; }

  Id attribute(const char* name) const {
    if (!has(name)) fail(name, "the map has no attribute '" + std::string(name) + "'");
    const hid_t id = H5Aopen(file_, name, H5P_DEFAULT);
    if (id < 0) fail(name, "the attribute cannot be read");
    return Id(id, H5Aclose);
  }

  std::string string(const char* name) const {
    Id a = attribute(name);
    Id type(H5Aget_type(a.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING) fail(name, "the attribute is not a string");
    if (H5Tis_variable_str(type.get()) > 0) {
      Id memory(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(memory.get(), H5T_VARIABLE);
      char* text = nullptr;
      if (H5Aread(a.get(), memory.get(), &text) < 0 || text == nullptr) {
        fail(name, "the attribute cannot be read");
      }
      std::string value(text);
      H5free_memory(text);
      return value;
    }
    std::string value(H5Tget_size(type.get()), '\0');
    if (H5Aread(a.get(), type.get(), value.data()) < 0) fail(name, "the attribute cannot be read");
    value.erase(std::find(value.begin(), value.end(), '\0'), value.end());
    return value;
  }

  /// `count` numbers (0: a scalar) of a numeric attribute, converted to `memory_type`.
  void numbers(const char* name, hid_t memory_type, void* out, hssize_t count,
               H5T_class_t type_class) const {
    Id a = attribute(name);
    Id type(H5Aget_type(a.get()), H5Tclose);
    Id space(H5Aget_space(a.get()), H5Sclose);
    const hssize_t have = H5Sget_simple_extent_npoints(space.get());
    if (H5Tget_class(type.get()) != type_class || have != std::max<hssize_t>(1, count)) {
      fail(name, std::string("the attribute is not ") +
                     (count == 0 ? "one " : std::to_string(count) + " ") +
                     (type_class == H5T_FLOAT ? "floating-point number" : "integer") +
                     (count > 1 ? "s" : ""));
    }
    if (H5Aread(a.get(), memory_type, out) < 0) fail(name, "the attribute cannot be read");
  }
  double real(const char* name) const {
    double x = 0;
    numbers(name, H5T_NATIVE_DOUBLE, &x, 0, H5T_FLOAT);
    return x;
  }
  std::int64_t integer(const char* name) const {
    std::int64_t x = 0;
    numbers(name, H5T_NATIVE_INT64, &x, 0, H5T_INTEGER);
    return x;
  }
  Vector3d vector3(const char* name) const {
    double x[3] = {0, 0, 0};
    numbers(name, H5T_NATIVE_DOUBLE, x, 3, H5T_FLOAT);
    return Vector3d(x[0], x[1], x[2]);
  }

  template <class T>
  std::vector<T> dataset(const char* name, hid_t memory_type, H5T_class_t type_class,
                         const std::vector<hsize_t>& dims) const {
    if (H5Lexists(file_, name, H5P_DEFAULT) <= 0) {
      fail(name, "the map has no dataset '" + std::string(name) + "'");
    }
    Id d(H5Dopen2(file_, name, H5P_DEFAULT), H5Dclose);
    if (!d.ok()) fail(name, "is not a dataset");
    Id type(H5Dget_type(d.get()), H5Tclose);
    if (H5Tget_class(type.get()) != type_class) {
      fail(name, std::string("the dataset is not of ") +
                     (type_class == H5T_FLOAT ? "floating-point numbers" : "integers"));
    }
    Id space(H5Dget_space(d.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> have(static_cast<size_t>(std::max(rank, 0)));
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), have.data(), nullptr);
    if (have != dims) fail(name, "the dataset has shape " + shape(have) + ", not " + shape(dims));
    size_t n = 1;
    for (hsize_t x : dims) n *= static_cast<size_t>(x);
    std::vector<T> out(n);
    if (H5Dread(d.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
      fail(name, "the dataset cannot be read: the file is truncated or corrupt");
    }
    return out;
  }

  static std::string shape(const std::vector<hsize_t>& dims) {
    std::string s = "[";
    for (size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
    return s + "]";
  }

 private:
  hid_t file_;
  std::string path_;
};

}  // namespace

void writeReachMap(const ReachMap& map, const std::string& path) {
  silenceHdf5();
  checkSizes(map, path);
  // Written beside the target and renamed over it: a reader never sees half a map.
  const std::string partial = path + ".partial";
  try {
    Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    H5Pset_obj_track_times(fcpl.get(), 0);  // the root group's time stamps
    Id file(H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose);
    if (!file.ok()) throw Error(path, {}, "cannot create the file");
    MapWriter w(file.get(), path);
    const ReachMapInfo& info = map.info;
    w.string("format", kReachMapFormat);
    w.integer("format_version", kReachMapFormatVersion);
    for (const StringField& f : kStringFields) w.string(f.name, info.*f.member);
    for (const IntField& f : kIntFields) w.integer(f.name, info.*f.member);
    for (const RealField& f : kRealFields) w.real(f.name, info.*f.member);
    for (const FlagField& f : kFlagFields) w.integer(f.name, info.*f.member ? 1 : 0);
    for (const CountField& f : kCountFields) w.integer(f.name, info.*f.member);
    w.numbers("seed", H5T_STD_U64LE, H5T_NATIVE_UINT64, &info.seed, 0);
    w.vector3("reach_centre", info.reach_centre);
    w.vector3("grid_origin", map.grid.origin);
    w.real("resolution", map.grid.resolution);
    w.numbers("size", H5T_STD_I64LE, H5T_NATIVE_INT64, map.grid.size.data(), 3);

    const std::vector<hsize_t> dims = {static_cast<hsize_t>(map.grid.size[0]),
                                       static_cast<hsize_t>(map.grid.size[1]),
                                       static_cast<hsize_t>(map.grid.size[2])};
    w.dataset("count", H5T_STD_U16LE, H5T_NATIVE_UINT16, dims, map.count.data());
    w.dataset("fraction", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, map.fraction.data());
    w.dataset("manipulability_mean", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims,
              map.manipulability_mean.data());
    w.dataset("manipulability_max", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims,
              map.manipulability_max.data());
    std::vector<double> q;
    q.reserve(map.orientations.size() * 4);
    for (const Eigen::Quaterniond& o : map.orientations) q.insert(q.end(), {o.w(), o.x(), o.y(), o.z()});
    w.dataset("orientations", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
              {static_cast<hsize_t>(map.orientations.size()), 4}, q.data());
    if (map.hasReachedBits()) {
      std::vector<hsize_t> bits = dims;
      bits.push_back(static_cast<hsize_t>(map.reachedBytesPerVoxel()));
      w.dataset("reached", H5T_STD_U8LE, H5T_NATIVE_UINT8, bits, map.reached.data());
    }
    if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) {
      throw Error(path, {}, "cannot write the file (HDF5 error)");
    }
  } catch (...) {  // the file closed, nothing half-written is left
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    throw Error(path, {}, "cannot replace the file: " + ec.message());
  }
}

ReachMap readReachMap(const std::string& path) {
  silenceHdf5();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error(path, {}, std::filesystem::exists(path, ec) ? "is not a regular file"
                                                            : "cannot open the file: no such file");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw Error(path, {}, "is not an HDF5 file (nor a cyclik reachability map)");
  }
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) {
    throw Error(path, {}, "cannot be opened as HDF5: the file is truncated or corrupt");
  }
  MapReader r(file.get(), path);
  if (!r.has("format")) {
    r.fail("format", "is not a cyclik reachability map: the HDF5 file has no 'format' attribute");
  }
  const std::string format = r.string("format");
  if (format != kReachMapFormat) {
    r.fail("format", "is a '" + format + "' file, not a cyclik reachability map ('" +
                         kReachMapFormat + "')");
  }
  const std::int64_t version = r.integer("format_version");
  if (version != kReachMapFormatVersion) {
    r.fail("format_version", "has format version " + std::to_string(version) +
                                 "; this library reads version " +
                                 std::to_string(kReachMapFormatVersion));
  }
  ReachMap map;
  ReachMapInfo& info = map.info;
  for (const StringField& f : kStringFields) info.*f.member = r.string(f.name);
  for (const IntField& f : kIntFields) info.*f.member = static_cast<int>(r.integer(f.name));
  for (const RealField& f : kRealFields) info.*f.member = r.real(f.name);
  for (const FlagField& f : kFlagFields) info.*f.member = r.integer(f.name) != 0;
  for (const CountField& f : kCountFields) info.*f.member = r.integer(f.name);
  r.numbers("seed", H5T_NATIVE_UINT64, &info.seed, 0, H5T_INTEGER);
  info.reach_centre = r.vector3("reach_centre");
  map.grid.origin = r.vector3("grid_origin");
  map.grid.resolution = r.real("resolution");
  r.numbers("size", H5T_NATIVE_INT64, map.grid.size.data(), 3, H5T_INTEGER);
  for (std::int64_t n : map.grid.size) {
    if (n < 1 || n > (std::int64_t{1} << 31)) r.fail("size", "the grid size is not positive");
  }
  if (!(map.grid.resolution > 0)) r.fail("resolution", "the resolution is not positive");
  if (info.directions < 1 || info.rolls < 1 ||
      static_cast<std::int64_t>(info.directions) * info.rolls > 65535) {
    r.fail("directions", "the orientation counts are not 1 .. 65535");
  }

  const std::vector<hsize_t> dims = {static_cast<hsize_t>(map.grid.size[0]),
                                     static_cast<hsize_t>(map.grid.size[1]),
                                     static_cast<hsize_t>(map.grid.size[2])};
  const auto poses = static_cast<hsize_t>(info.directions) * static_cast<hsize_t>(info.rolls);
  map.count = r.dataset<std::uint16_t>("count", H5T_NATIVE_UINT16, H5T_INTEGER, dims);
  map.fraction = r.dataset<double>("fraction", H5T_NATIVE_DOUBLE, H5T_FLOAT, dims);
  map.manipulability_mean =
      r.dataset<double>("manipulability_mean", H5T_NATIVE_DOUBLE, H5T_FLOAT, dims);
  map.manipulability_max =
      r.dataset<double>("manipulability_max", H5T_NATIVE_DOUBLE, H5T_FLOAT, dims);
  const std::vector<double> q =
      r.dataset<double>("orientations", H5T_NATIVE_DOUBLE, H5T_FLOAT, {poses, 4});
  map.orientations.reserve(poses);
  for (size_t p = 0; p < poses; ++p) {
    map.orientations.emplace_back(q[4 * p], q[4 * p + 1], q[4 * p + 2], q[4 * p + 3]);
  }
  if (H5Lexists(file.get(), "reached", H5P_DEFAULT) > 0) {
    std::vector<hsize_t> bits = dims;
    bits.push_back(static_cast<hsize_t>(map.reachedBytesPerVoxel()));
    map.reached = r.dataset<std::uint8_t>("reached", H5T_NATIVE_UINT8, H5T_INTEGER, bits);
  }
  return map;
}

}  // namespace cyclik::batch
