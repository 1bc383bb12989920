// Meshes through assimp: formats, units and axes, scale, sharing, bad and truncated files.

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <cmath>
#include <string>

#include "cyclik/collision/collision_world.hpp"
#include "cyclik/collision/mesh_loader.hpp"
#include "support.hpp"

namespace cyclik {
namespace {

using test::errorOf;
using test::kDataDir;
using ::testing::HasSubstr;

/// The mesh's bounding box, to assimp's single precision.
void expectBox(const MeshGeometry& mesh, const Vector3d& min, const Vector3d& max) {
  EXPECT_LT((mesh.aabb_local.min_ - min).cwiseAbs().maxCoeff(), 1e-7)
      << mesh.aabb_local.min_.transpose();
  EXPECT_LT((mesh.aabb_local.max_ - max).cwiseAbs().maxCoeff(), 1e-7)
      << mesh.aabb_local.max_.transpose();
}

TEST(Mesh, ObjQuadsAreTriangulated) {
  const auto mesh = loadMesh(kDataDir + "/cube.obj");
  EXPECT_EQ(mesh->num_tris, 12);
  EXPECT_EQ(mesh->num_vertices, 8);
  expectBox(*mesh, Vector3d::Constant(-0.5), Vector3d::Constant(0.5));
}

TEST(Mesh, ScalePerAxis) {
  const auto mesh = loadMesh(kDataDir + "/cube.obj", Vector3d(0.2, 0.3, 0.25));
  expectBox(*mesh, Vector3d(-0.1, -0.15, -0.125), Vector3d(0.1, 0.15, 0.125));
}

/// The signed volume of a closed mesh: positive when its triangles wind outwards.
double signedVolume(const MeshGeometry& mesh) {
  double v = 0.0;
  for (int t = 0; t < mesh.num_tris; ++t) {
    const fcl::Triangle& tri = mesh.tri_indices[t];
    v += mesh.vertices[tri[0]].dot(mesh.vertices[tri[1]].cross(mesh.vertices[tri[2]])) / 6.0;
  }
  return v;
}

// A negative scale mirrors the mesh (humanoids' left and right parts): the vertices mirrored,
// the triangles still winding outwards, so that the mirrored mesh is the same solid.
TEST(Mesh, ANegativeScaleMirrorsTheMeshAndKeepsItOutwards) {
  const auto mesh = loadMesh(kDataDir + "/box_mm_zup.dae", Vector3d(1, 1, 1));
  const auto mirrored = loadMesh(kDataDir + "/box_mm_zup.dae", Vector3d(1, 1, -1));
  expectBox(*mirrored, Vector3d(-0.05, -0.1, -0.65), Vector3d(0.05, 0.1, -0.35));
  EXPECT_GT(signedVolume(*mesh), 0.0);
  EXPECT_NEAR(signedVolume(*mirrored), signedVolume(*mesh), 1e-12);
  const auto twice = loadMesh(kDataDir + "/box_mm_zup.dae", Vector3d(-1, 1, -1));  // a rotation
  EXPECT_NEAR(signedVolume(*twice), signedVolume(*mesh), 1e-12);
}

TEST(Mesh, ColladaUnitAndNodeTransformAreApplied) {
  // 100 x 200 x 300 mm box, its node moved 500 mm up, <unit meter="0.001">, Z_UP.
  const auto mesh = loadMesh(kDataDir + "/box_mm_zup.dae");
  EXPECT_EQ(mesh->num_tris, 12);
  expectBox(*mesh, Vector3d(-0.05, -0.1, 0.35), Vector3d(0.05, 0.1, 0.65));
}

TEST(Mesh, ColladaUpAxisIsNotApplied) {
  // Y_UP file: the axes stay as written (a Y_UP -> Z_UP rotation would swap y and z).
  const auto mesh = loadMesh(kDataDir + "/box_yup.dae");
  expectBox(*mesh, Vector3d(-0.5, -1.0, -1.5), Vector3d(0.5, 1.0, 1.5));
}

TEST(Mesh, RobotiqMillimetreColladaScaledByTheUrdf) {
  // The file's vertices span x -7.5..7.5, y -23.9018..5.99635, z -5.99635..44.5149 (mm, Y_UP,
  // no <unit>); the URDF scales by 0.001.
  const auto mesh = loadMesh(
      test::kRobotsDir + "/robotiq_2f_85/meshes/collision/robotiq_arg2f_85_inner_finger.dae",
      Vector3d::Constant(0.001));
  EXPECT_EQ(mesh->num_tris, 368);
  EXPECT_TRUE(mesh->aabb_local.min_.isApprox(Vector3d(-0.0075, -0.0239018, -0.00599635), 1e-6));
  EXPECT_TRUE(mesh->aabb_local.max_.isApprox(Vector3d(0.0075, 0.00599635, 0.0445149), 1e-6));
}

Error meshError(const std::string& file, const Vector3d& scale = Vector3d::Ones()) {
  const auto e = errorOf([&] { loadMesh(kDataDir + "/" + file, scale); });
  if (!e) throw std::runtime_error("no error for " + file);
  EXPECT_EQ(e->file(), kDataDir + "/" + file);
  return *e;
}

TEST(MeshErrors, MissingEmptyCorrupt) {
  EXPECT_THAT(meshError("missing.stl").what(), HasSubstr("does not exist"));
  EXPECT_THAT(meshError("empty.stl").what(), HasSubstr("empty (0 bytes)"));
  EXPECT_THAT(meshError("zero_facets.stl").what(), HasSubstr("no facets"));
  EXPECT_THAT(meshError("corrupt.stl").what(), HasSubstr("truncated binary STL"));
  EXPECT_THAT(meshError("corrupt.dae").what(), HasSubstr("malformed XML"));
  EXPECT_THAT(meshError("lines_only.obj").what(), HasSubstr("cannot read the mesh"));
  EXPECT_THAT(meshError("packages").what(), HasSubstr("not a regular file"));
  EXPECT_THAT(meshError("cube.obj", Vector3d(1, 0, 1)).what(), HasSubstr("scale"));
  EXPECT_THAT(meshError("cube.obj", Vector3d(1, 1, std::nan(""))).what(), HasSubstr("scale"));
}

TEST(MeshErrors, WorldObstaclesNameTheEntry) {
  CollisionWorld world;
  world.setSource("scene.json");
  const auto e = errorOf([&] {
    world.addMesh("crate", kDataDir + "/corrupt.stl", Vector3d::Ones(), Isometry3d::Identity());
  });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), "scene.json");
  EXPECT_EQ(e->element(), "obstacle 'crate'");
  EXPECT_THAT(e->what(), HasSubstr("corrupt.stl"));
  EXPECT_EQ(world.size(), 0);
}

TEST(Mesh, WorldSharesMeshesOfTheSameFileAndScale) {
  CollisionWorld world;
  const std::string cube = kDataDir + "/cube.obj";
  world.addMesh("a", cube, Vector3d::Ones(), Isometry3d::Identity());
  world.addMesh("b", cube, Vector3d::Ones(), Isometry3d::Identity());
  world.addMesh("c", cube, Vector3d::Constant(2), Isometry3d::Identity());
  EXPECT_EQ(world.geometry(0), world.geometry(1));
  EXPECT_NE(world.geometry(0), world.geometry(2));
}

/// Mesh files written by the test into a directory of its own, removed after.
class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = std::filesystem::temp_directory_path() /
           ("cyclik_mesh_test_" + name + "_" + std::to_string(std::random_device()()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  /// The cyclik::Error loading `bytes` as the file `name` gives, naming that file.
  Error errorFor(const std::string& name, const std::string& bytes) const {
    const std::string path = write(name, bytes);
    const auto e = errorOf([&] { loadMesh(path); });
    if (!e) throw std::runtime_error("no error for " + name);
    EXPECT_EQ(e->file(), path);
    return *e;
  }

  std::filesystem::path dir_;
};

/// An ASCII STL of `facets` triangles, in the layout exporters write.
std::string asciiStl(int facets) {
  std::string text = "solid strip\n";
  for (int k = 0; k < facets; ++k) {
    const std::string x0 = std::to_string(k), x1 = std::to_string(k + 1);
    text += "  facet normal 0 0 1\n    outer loop\n      vertex " + x0 + " 0 0\n      vertex " +
            x1 + " 0 0\n      vertex " + x0 + " 1 0\n    endloop\n  endfacet\n";
  }
  return text + "endsolid strip\n";
}

/// A binary STL of `facets` triangles whose 80-byte header begins with `header`.
std::string binaryStl(int facets, const std::string& header) {
  std::string bytes = header;
  bytes.resize(80, ' ');
  const auto u32 = static_cast<uint32_t>(facets);
  bytes.append(reinterpret_cast<const char*>(&u32), 4);
  for (int k = 0; k < facets; ++k) {
    const float v[12] = {0, 0, 1, float(k), 0, 0, float(k + 1), 0, 0, float(k), 1, 0};
    bytes.append(reinterpret_cast<const char*>(v), sizeof v);
    bytes.append(2, '\0');  // attribute byte count
  }
  return bytes;
}

constexpr const char* kPly =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

TEST_F(MeshFiles, OnlyStlColladaAndObjAreRead) {
  // assimp reads this valid PLY triangle; its PLY reader hangs, aborts or crashes on bad ones
  // (the 16 bytes below hang it), so PLY and every other format is refused before assimp.
  Error e = errorFor("triangle.ply", kPly);
  EXPECT_THAT(e.what(), HasSubstr("'.ply' is not one cyclik reads (it holds a PLY file)"));
  EXPECT_THAT(e.hint(), HasSubstr("STL"));
  EXPECT_THAT(errorFor("hang.ply", "ply\nformat ascii").what(), HasSubstr("a PLY file"));
  EXPECT_THAT(errorFor("triangle", kPly).what(), HasSubstr("no extension"));
  EXPECT_THAT(errorFor("triangle.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").what(),
              HasSubstr("'.off' is not one cyclik reads"));
  // The extension in any letter case.
  EXPECT_EQ(loadMesh(write("strip.STL", binaryStl(3, "cyclik")))->num_tris, 3);
}

TEST_F(MeshFiles, ContentMustBeTheFormatTheExtensionNames) {
  EXPECT_THAT(errorFor("ply.stl", kPly).what(), HasSubstr("not an STL file: it holds a PLY file"));
  EXPECT_THAT(errorFor("ply.dae", kPly).what(),
              HasSubstr("not a COLLADA file: it holds a PLY file, not XML"));
  EXPECT_THAT(errorFor("ply.obj", kPly).what(),
              HasSubstr("not a Wavefront OBJ file: it holds a PLY file"));
  EXPECT_THAT(errorFor("newline.obj", std::string("\n") + kPly).what(),
              HasSubstr("not a Wavefront OBJ file: it holds a PLY file"));
  EXPECT_THAT(errorFor("scene.dae", "<?xml version=\"1.0\"?>\n<scene/>\n").what(),
              HasSubstr("its XML root element is <scene>, not <COLLADA>"));
  EXPECT_THAT(errorFor("stl.obj", binaryStl(2, "binary")).what(),
              HasSubstr("not a Wavefront OBJ file: it holds a binary STL"));
  EXPECT_THAT(errorFor("obj.stl", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").what(),
              HasSubstr("not an STL file: it holds Wavefront OBJ text"));
}

TEST_F(MeshFiles, TruncatedAsciiStlIsRefused) {
  const std::string stl = asciiStl(40);
  ASSERT_EQ(loadMesh(write("strip.stl", stl))->num_tris, 40);
  // Cut at half: assimp 5.2 reads the 20 facets before the cut and says nothing. The error
  // names the line where the file ends.
  const Error half = errorFor("half.stl", stl.substr(0, stl.size() / 2));
  EXPECT_THAT(half.what(), HasSubstr("truncated ASCII STL"));
  EXPECT_THAT(half.what(),
              HasSubstr("ends inside the solid of line 1, without 'endsolid' (20 complete "
                        "facets before the cut)"));
  EXPECT_EQ(half.element(), "line 142");
  // Every facet there, but no 'endsolid'.
  const Error end = errorFor("end.stl", stl.substr(0, stl.rfind("endsolid")));
  EXPECT_THAT(end.what(), HasSubstr("without 'endsolid' (40 complete facets before the cut)"));
  // A facet without its third vertex, one without 'endfacet'.
  std::string two = stl;
  two.erase(two.find("      vertex 0 1 0\n"), 19);
  EXPECT_THAT(errorFor("two.stl", two).what(), HasSubstr("'vertex' expected in the facet of line 2, not 'endloop'"));
  std::string open = stl;
  open.erase(open.find("  endfacet\n"), 11);
  const Error unclosed = errorFor("open.stl", open);
  EXPECT_THAT(unclosed.what(), HasSubstr("'endfacet' expected in the facet of line 2, not 'facet'"));
  EXPECT_EQ(unclosed.element(), "line 8");
  // Words out of place (found by fuzzing: assimp 5.2 leaked its scene on them).
  std::string stray = stl;
  stray.replace(stray.find("    outer loop\n"), 15, "    out loop\n");
  EXPECT_THAT(errorFor("stray.stl", stray).what(),
              HasSubstr("'outer' expected in the facet of line 2, not 'out'"));
}

// Found by fuzzing: a normal or vertex that is not three numbers made assimp 5.2 leak its scene.
TEST_F(MeshFiles, AsciiStlFacetsHoldThreeNumbers) {
  const std::string stl = asciiStl(4);
  ASSERT_EQ(loadMesh(write("good.stl", stl))->num_tris, 4);
  std::string normal = stl;
  normal.replace(normal.find("facet normal ") + 13, 1, "-:");
  EXPECT_THAT(errorFor("normal.stl", normal).what(),
              HasSubstr("'facet normal' is not followed by three numbers ('-:"));
  std::string vertex = stl;
  vertex.replace(vertex.find("vertex 0 1 0"), 12, "vertex 0 1");
  EXPECT_THAT(errorFor("vertex.stl", vertex).what(),
              HasSubstr("'vertex' is not followed by three numbers"));
  std::string plus = stl;  // a leading '+' is a number
  plus.replace(plus.find("vertex 0 1 0"), 12, "vertex +0 +1e0 0");
  EXPECT_EQ(loadMesh(write("plus.stl", plus))->num_tris, 4);
}

TEST_F(MeshFiles, TruncatedBinaryStlIsRefused) {
  const std::string stl = binaryStl(12, "cyclik strip");
  const Error e = errorFor("cut.stl", stl.substr(0, 84 + 50 * 6 + 20));
  EXPECT_THAT(e.what(), HasSubstr("truncated binary STL: the header announces 12 triangles "
                                  "(684 bytes), the file holds 6 (404 bytes)"));
  EXPECT_THAT(errorFor("long.stl", stl + "xx").what(),
              HasSubstr("corrupt binary STL: the header announces 12 triangles (684 bytes) but "
                        "the file has 686 bytes"));
  // A header beginning with "solid", as many exporters write: assimp 5.2 then reads the cut
  // file as ASCII.
  const std::string solid = binaryStl(12, "solid strip");
  EXPECT_THAT(errorFor("solid_cut.stl", solid.substr(0, 600)).what(),
              HasSubstr("truncated binary STL: the header announces 12 triangles"));
  // 88 bytes that announce 85899346 triangles: 84 + 50 n wraps to 88 in 32 bits.
  std::string wrap = binaryStl(0, "wrap");
  const uint32_t n = 85899346;
  std::memcpy(&wrap[80], &n, 4);
  wrap.append(4, '\0');
  EXPECT_THAT(errorFor("wrap.stl", wrap).what(), HasSubstr("announces 85899346 triangles"));
}

TEST_F(MeshFiles, BinaryStlWhoseHeaderBeginsWithSolidIsReadAsBinary) {
  const auto mesh = loadMesh(write("solid.stl", binaryStl(12, "solid strip")));
  EXPECT_EQ(mesh->num_tris, 12);
  expectBox(*mesh, Vector3d::Zero(), Vector3d(12, 1, 0));
}

TEST_F(MeshFiles, EveryTruncationOfAnStlIsRefused) {
  // Each cut before the final 'endsolid' keyword (ASCII) or the last byte (binary).
  const std::string ascii = asciiStl(3), binary = binaryStl(3, "solid strip");
  const size_t ascii_end = ascii.rfind("endsolid") + 8;
  for (size_t cut = 1; cut < ascii_end; ++cut) {
    EXPECT_TRUE(errorOf([&] { loadMesh(write("a.stl", ascii.substr(0, cut))); })) << cut;
  }
  for (size_t cut = 1; cut < binary.size(); ++cut) {
    EXPECT_TRUE(errorOf([&] { loadMesh(write("b.stl", binary.substr(0, cut))); })) << cut;
  }
}

TEST_F(MeshFiles, EveryTruncationOfAColladaFileIsRefused) {
  // assimp's XML parser refuses every cut; the checks before it must not crash on one. Every
  // third cut, and each of the last ones.
  const std::string dae = readTextFile(kDataDir + "/box_mm_zup.dae");
  const size_t end = dae.rfind("</COLLADA>") + 10;
  for (size_t cut = 1; cut < end; cut += cut + 20 < end ? 3 : 1) {
    EXPECT_TRUE(errorOf([&] { loadMesh(write("c.dae", dae.substr(0, cut))); })) << cut;
  }
}

/// A COLLADA document: one triangle in the geometry "g" and `nodes` for its scene, whose node
/// "top" instances the library node `top`; `triangles` replaces the geometry's <triangles>.
std::string collada(const std::string& nodes, const std::string& top = "n0",
                    const std::string& accessor = "count=\"3\" stride=\"3\"",
                    const std::string& array = "float_array",
                    const std::string& triangles =
                        "<triangles count=\"1\"><input "
                        "semantic=\"VERTEX\" source=\"#v\" "
                        "offset=\"0\"/><p>0 1 2</p></triangles>") {
  return "<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\"><library_geometries>"
         "<geometry id=\"g\"><mesh><source id=\"s\"><" +
         array + " id=\"a\" count=\"9\">0 0 0 1 0 0 0 1 0</" + array +
         "><technique_common><accessor source=\"#a\" " + accessor +
         "><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
         "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#s\"/></vertices>" +
         triangles +
         "</mesh></geometry></library_geometries>"
         "<library_nodes>" +
         nodes +
         "</library_nodes><library_visual_scenes><visual_scene id=\"vs\"><node id=\"top\">"
         "<instance_node url=\"#" +
         top +
         "\"/></node></visual_scene></library_visual_scenes>"
         "<scene><instance_visual_scene url=\"#vs\"/></scene></COLLADA>\n";
}

TEST_F(MeshFiles, ColladaRecursionIsBounded) {
  const std::string leaf = "<node id=\"leaf\"><instance_geometry url=\"#g\"/></node>";
  ASSERT_EQ(loadMesh(write("ok.dae", collada(leaf, "leaf")))->num_tris, 1);
  // A node that instances itself: assimp 5.2 recurses until the stack overflows.
  const Error cycle =
      errorFor("cycle.dae", collada("<node id=\"n0\"><node id=\"n1\"><instance_node url=\"#n0\"/>"
                                    "</node></node>" +
                                    leaf));
  EXPECT_THAT(cycle.what(), HasSubstr("the COLLADA node 'n0' instances itself"));
  EXPECT_THAT(cycle.element(), HasSubstr("line 2"));
  // Nodes nested 10,000 deep (100 kB): the same overflow.
  std::string deep;
  for (int k = 0; k < 10000; ++k) deep += "<node>";
  deep += "<instance_geometry url=\"#g\"/>";
  for (int k = 0; k < 10000; ++k) deep += "</node>";
  EXPECT_THAT(errorFor("deep.dae", collada("<node id=\"n0\">" + deep + "</node>")).what(),
              HasSubstr("the XML nests deeper than 128 elements"));
  // Ten instances a level, six levels: 10^6 copies of the triangle, memory and time without
  // bound as the levels grow.
  std::string levels;
  for (int k = 0; k < 6; ++k) {
    levels += "<node id=\"n" + std::to_string(k) + "\">";
    for (int i = 0; i < 10; ++i)
      levels += "<instance_node url=\"#n" + std::to_string(k + 1) + "\"/>";
    levels += "</node>";
  }
  levels += "<node id=\"n6\"><instance_geometry url=\"#g\"/></node>";
  EXPECT_THAT(errorFor("bomb.dae", collada(levels)).what(),
              HasSubstr("expands to more than 100000 nodes through <instance_node>"));
}

TEST_F(MeshFiles, ColladaAccessorsStayInsideTheirArrays) {
  const std::string leaf = "<node id=\"leaf\"><instance_geometry url=\"#g\"/></node>";
  // assimp 5.2 indexes the array with the accessor's offset and stride unchecked: a segfault.
  const Error offset = errorFor(
      "offset.dae", collada(leaf, "leaf", "count=\"3\" stride=\"3\" offset=\"100000000\""));
  EXPECT_THAT(offset.what(), HasSubstr("the <accessor> of source 's' reads 3 items of stride 3 "
                                       "from offset 100000000 (100000009 values) of the array "
                                       "'a', which holds 9"));
  EXPECT_THAT(errorFor("count.dae", collada(leaf, "leaf", "count=\"300\" stride=\"3\"")).what(),
              HasSubstr("reads 300 items of stride 3"));
  EXPECT_THAT(errorFor("negative.dae", collada(leaf, "leaf", "count=\"-3\" stride=\"3\"")).what(),
              HasSubstr("has a count, stride or offset that is not a number"));
  // Positions read from an array of names: through an empty array of numbers, a segfault.
  EXPECT_THAT(
      errorFor("names.dae", collada(leaf, "leaf", "count=\"3\" stride=\"3\"", "Name_array")).what(),
      HasSubstr("the <input semantic=\"POSITION\"> reads numbers from the source 's', whose "
                "array 'a' holds names"));
}

TEST_F(MeshFiles, ColladaAnimationsLoadAndTheirKeysAreNumbers) {
  // A sampler whose INTERPOLATION input reads a Name_array (LINEAR LINEAR), as exporters write.
  const std::string dae = readTextFile(kDataDir + "/box_animated.dae");
  const auto mesh = loadMesh(kDataDir + "/box_animated.dae");
  EXPECT_EQ(mesh->num_tris, 12);
  expectBox(*mesh, Vector3d::Constant(-0.5), Vector3d::Constant(0.5));
  // Its key values (OUTPUT) read from that array of names instead: assimp 5.2 reads them as
  // numbers, through an empty array.
  std::string names = dae;
  const std::string output = "semantic=\"OUTPUT\" source=\"#box-anim-output\"";
  ASSERT_NE(names.find(output), std::string::npos);
  names.replace(names.find(output), output.size(),
                "semantic=\"OUTPUT\" source=\"#box-anim-interpolation\"");
  const Error e = errorFor("output.dae", names);
  EXPECT_THAT(e.what(), HasSubstr("the <input semantic=\"OUTPUT\"> reads numbers from the source "
                                  "'box-anim-interpolation', whose array "
                                  "'box-anim-interpolation-array' holds names"));
  EXPECT_THAT(e.element(), HasSubstr("line 37"));
}

TEST_F(MeshFiles, ColladaIndexListsAreNumbersMatchingTheirCount) {
  const std::string leaf = "<node id=\"leaf\"><instance_geometry url=\"#g\"/></node>";
  const auto withTriangles = [&](const std::string& triangles) {
    return collada(leaf, "leaf", "count=\"3\" stride=\"3\"", "float_array", triangles);
  };
  const std::string input = "<input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>";
  ASSERT_EQ(loadMesh(write("ok.dae", withTriangles("<polygons count=\"2\">" + input +
                                                   "<p>0 1 2</p><p>2 1 0</p></polygons>")))
                ->num_tris,
            2);
  // A letter among the indices: assimp 5.2 does not advance past it and grows its index list
  // until memory runs out; an entity or CDATA section the same once decoded.
  for (const char* indices : {"0 1 x 2", "0 1 &#120; 2", "<![CDATA[0 1 x 2]]>"}) {
    const Error e = errorFor("letter.dae", withTriangles("<triangles count=\"1\">" + input + "<p>" +
                                                         indices + "</p></triangles>"));
    EXPECT_THAT(e.what(), HasSubstr("the <p> index list holds '"));
    EXPECT_THAT(e.what(), HasSubstr("': indices are integers separated by white space"));
  }
  // <p> lists that disagree with the count: an assert of Debian's assimp aborts the process.
  EXPECT_THAT(errorFor("two.dae", withTriangles("<triangles count=\"1\">" + input +
                                                "<p>0 1 2</p><p>0 1 2</p></triangles>"))
                  .what(),
              HasSubstr("the <triangles count=\"1\"> holds 2 <p> index lists, not one"));
  EXPECT_THAT(errorFor("polygons.dae",
                       withTriangles("<polygons count=\"2\">" + input + "<p>0 1 2</p></polygons>"))
                  .what(),
              HasSubstr("the <polygons count=\"2\"> holds 1 <p> index lists, not one a polygon"));
}

}  // namespace
}  // namespace cyclik
