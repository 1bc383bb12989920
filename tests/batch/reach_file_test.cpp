// The reachability map file: what is written reads back, the same map gives the same bytes (no
// time stamps), and foreign, corrupt, truncated or misshapen files are refused naming the file
// and the fault; the PNG picture.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "cyclik/batch/reach_job.hpp"
#include "cyclik/batch/reach_map.hpp"
#include "cyclik/kinematics/error.hpp"
#include "reach_support.hpp"

namespace cyclik::batch {
namespace {

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::vector<char> bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// A small map with the reached bits, computed once.
const ReachMap& smallMap() {
  static const ReachMap map = [] {
    ReachMapSpec spec = test::ur5Spec(0.2, 5);
    spec.rolls = 2;
    spec.store_reached = true;
    return test::computeMap(ReachJob(spec));
  }();
  return map;
}

void expectRefused(const std::string& path, const std::string& what) {
  try {
    readReachMap(path);
    ADD_FAILURE() << "no error for " << what;
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(ReachFile, RoundTrip) {
  const ReachMap& map = smallMap();
  ASSERT_GT(map.info.reached_poses, 0);
  ASSERT_TRUE(map.hasReachedBits());
  const std::string path = tempPath("round_trip.h5");
  writeReachMap(map, path);
  const ReachMap back = readReachMap(path);
  EXPECT_EQ(back.grid.origin, map.grid.origin);
  EXPECT_EQ(back.grid.resolution, map.grid.resolution);
  EXPECT_EQ(back.grid.size, map.grid.size);
  EXPECT_EQ(back.count, map.count);
  EXPECT_EQ(back.fraction, map.fraction);
  EXPECT_EQ(back.manipulability_mean, map.manipulability_mean);
  EXPECT_EQ(back.manipulability_max, map.manipulability_max);
  EXPECT_EQ(back.reached, map.reached);
  ASSERT_EQ(back.orientations.size(), 10u);
  for (size_t p = 0; p < 10; ++p) EXPECT_EQ(back.orientations[p].coeffs(), map.orientations[p].coeffs());
  const ReachMapInfo &a = back.info, &b = map.info;
  EXPECT_EQ(a.library_version, b.library_version);
  EXPECT_EQ(a.robot, "ur5_robot");
  EXPECT_EQ(a.urdf_digest, b.urdf_digest);
  EXPECT_EQ(a.base_link, "base_link");
  EXPECT_EQ(a.tip_link, "tool0");
  EXPECT_EQ(a.scene, "");
  EXPECT_EQ(a.directions, 5);
  EXPECT_EQ(a.rolls, 2);
  EXPECT_EQ(a.position_tolerance, b.position_tolerance);
  EXPECT_EQ(a.orientation_tolerance, b.orientation_tolerance);
  EXPECT_EQ(a.attempts, b.attempts);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_TRUE(a.self_collision);
  EXPECT_FALSE(a.world_collision);
  EXPECT_EQ(a.reach_centre, b.reach_centre);
  EXPECT_EQ(a.reach_radius, b.reach_radius);
  EXPECT_EQ(a.poses, b.poses);
  EXPECT_EQ(a.poses, map.grid.voxelCount() * 10);
  EXPECT_EQ(a.rejected_by_voxel + a.rejected_by_pose + a.solves, a.poses);
  EXPECT_EQ(a.reached_poses, b.reached_poses);
  EXPECT_EQ(a.ik_attempts, b.ik_attempts);
  // Counts, fractions and bits agree.
  std::int64_t reached = 0;
  for (std::int64_t v = 0; v < map.grid.voxelCount(); ++v) {
    int bits = 0;
    for (int p = 0; p < 10; ++p) bits += back.reachedBit(v, p) ? 1 : 0;
    EXPECT_EQ(bits, back.count[static_cast<size_t>(v)]);
    EXPECT_EQ(back.fraction[static_cast<size_t>(v)], bits / 10.0);
    reached += bits;
  }
  EXPECT_EQ(reached, a.reached_poses);
}

TEST(ReachFile, TheSameMapGivesTheSameBytes) {
  const std::string a = tempPath("same_a.h5"), b = tempPath("same_b.h5");
  writeReachMap(smallMap(), a);
  // Past a second of the clock: a time stamp in the file would differ.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  writeReachMap(smallMap(), b);
  const std::vector<char> bytes_a = bytesOf(a);
  EXPECT_GT(bytes_a.size(), 1000u);
  EXPECT_EQ(bytes_a, bytesOf(b));
  EXPECT_FALSE(std::filesystem::exists(a + ".partial"));
}

TEST(ReachFile, AssembleWritesTheMapAndItsPicture) {
  ReachMapSpec spec = test::ur5Spec(0.25, 3);
  spec.png = tempPath("assembled.png");
  const ReachJob job(spec);
  const std::vector<ChunkBytes> chunks = test::computeChunks(job);
  const std::string path = tempPath("assembled.h5");
  job.assemble([&](std::int64_t c) { return chunks[static_cast<size_t>(c)]; }, path);
  const ReachMap map = readReachMap(path);
  EXPECT_EQ(map.grid.size, job.grid().size);
  EXPECT_FALSE(map.hasReachedBits());
  const std::vector<char> png = bytesOf(spec.png);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(std::string(png.begin() + 1, png.begin() + 4), "PNG");
}

TEST(ReachFile, PictureHasThePanelsSize) {
  const ReachMap& map = smallMap();
  const auto n = static_cast<unsigned>(map.grid.size[0]);  // a cube
  const auto be32 = [](const std::vector<char>& b, size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(b[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(b[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(b[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(b[at + 3]));
  };
  const std::string path = tempPath("mid_planes.png");
  writeReachSlicesPng(map, path);
  std::vector<char> png = bytesOf(path);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(be32(png, 16), 4 * 8 + 3 * n * 4);  // width, IHDR
  EXPECT_EQ(be32(png, 20), 2 * 8 + n * 4);      // height
  ReachPictureOptions montage;
  montage.z_montage = true;
  montage.z_step = 1;
  montage.scale = 2;
  writeReachSlicesPng(map, path, montage);
  png = bytesOf(path);
  const unsigned columns = static_cast<unsigned>(std::ceil(std::sqrt(static_cast<double>(n))));
  EXPECT_EQ(be32(png, 16), 8 + columns * (n * 2 + 8));
  montage.scale = 0;
  EXPECT_THROW(writeReachSlicesPng(map, path, montage), std::invalid_argument);
}

TEST(ReachFile, MissingAndNonHdf5FilesAreRefused) {
  expectRefused(tempPath("no_such_map.h5"), "no such file");
  const std::string text = tempPath("not_hdf5.h5");
  std::ofstream(text) << "count,fraction\n1,0.5\n";
  expectRefused(text, "is not an HDF5 file");
}

TEST(ReachFile, TruncatedFilesAreRefused) {
  const std::string path = tempPath("whole.h5");
  writeReachMap(smallMap(), path);
  std::vector<char> bytes = bytesOf(path);
  for (size_t keep : {bytes.size() / 2, bytes.size() - 100, size_t{600}}) {
    SCOPED_TRACE(keep);
    const std::string cut = tempPath("truncated.h5");
    writeBytes(cut, std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(keep)));
    expectRefused(cut, "truncated");
  }
}

/// An HDF5 file written here with the C API: a dataset and, optionally, a `format` attribute.
void writeForeign(const std::string& path, const char* format) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hsize_t dims[1] = {4};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t data = H5Dcreate2(file, "values", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT,
                                H5P_DEFAULT);
  const double values[4] = {1, 2, 3, 4};
  H5Dwrite(data, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
  if (format != nullptr) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, std::strlen(format));
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t attribute = H5Acreate2(file, "format", type, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attribute, type, format);
    H5Aclose(attribute);
    H5Sclose(scalar);
    H5Tclose(type);
  }
  H5Dclose(data);
  H5Sclose(space);
  H5Fclose(file);
}

TEST(ReachFile, ForeignHdf5FilesAreRefused) {
  const std::string path = tempPath("foreign.h5");
  writeForeign(path, nullptr);
  expectRefused(path, "no 'format' attribute");
  writeForeign(path, "weather-grid");
  expectRefused(path, "is a 'weather-grid' file, not a cyclik reachability map");
}

TEST(ReachFile, MisshapenDatasetsAreRefused) {
  const std::string path = tempPath("misshapen.h5");
  writeReachMap(smallMap(), path);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "manipulability_max", H5P_DEFAULT), 0);
  const hsize_t dims[3] = {2, 3, 4};
  const hid_t space = H5Screate_simple(3, dims, nullptr);
  const hid_t data = H5Dcreate2(file, "manipulability_max", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT);
  H5Dclose(data);
  H5Sclose(space);
  ASSERT_GE(H5Ldelete(file, "count", H5P_DEFAULT), 0);
  H5Fclose(file);
  expectRefused(path, "no dataset 'count'");

  writeReachMap(smallMap(), path);
  const hid_t again = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(H5Ldelete(again, "fraction", H5P_DEFAULT), 0);
  const hid_t space2 = H5Screate_simple(3, dims, nullptr);
  H5Dclose(H5Dcreate2(again, "fraction", H5T_IEEE_F64LE, space2, H5P_DEFAULT, H5P_DEFAULT,
                      H5P_DEFAULT));
  H5Sclose(space2);
  H5Fclose(again);
  const auto n = std::to_string(smallMap().grid.size[0]);
  expectRefused(path, "has shape [2, 3, 4], not [" + n + ", " + n + ", " + n + "]");
}

TEST(ReachFile, WritingArraysOfTheWrongSizeIsRefused) {
  ReachMap map = smallMap();
  map.fraction.pop_back();
  const std::string path = tempPath("wrong_size.h5");
  try {
    writeReachMap(map, path);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.element(), "fraction");
  }
  EXPECT_THROW(writeReachMap(smallMap(), tempPath("no_such_dir/map.h5")), Error);
}

}  // namespace
}  // namespace cyclik::batch
