// The allowed-collision matrix: generation by sampling on a model with a known answer, the file
// format, errors.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/collision/collision.hpp"
#include "cyclik/urdf/urdf_loader.hpp"
#include "support.hpp"
#include "support/scratch_dir.hpp"

namespace cyclik {
namespace {

using test::errorOf;
using test::kDataDir;
using ::testing::HasSubstr;

CollisionModel acmArm() {
  const std::string path = kDataDir + "/acm_arm.urdf";
  UrdfChain chain;
  chain.tip_link = "tool0";
  const KinematicModel kinematics = loadUrdfModel(path, chain);
  return loadCollisionModel(path, kinematics);
}

TEST(AllowedCollisionMatrix, KnownAnswer) {
  const CollisionModel model = acmArm();
  ASSERT_EQ(model.links().size(), 5u);  // mount and tool0 have no geometry
  Rng rng(7);
  AcmGenerationOptions options;
  options.samples = 2000;
  AcmGenerationReport report;
  const AllowedCollisionMatrix acm = generateAllowedCollisionMatrix(model, rng, options, &report);
  const auto reason = [&](const char* a, const char* b) {
    return acm.reason(acm.find(a), acm.find(b));
  };
  EXPECT_EQ(reason("base_link", "link_1"), AllowedReason::kAdjacent);
  EXPECT_EQ(reason("link_1", "link_2"), AllowedReason::kAdjacent);  // through `mount`
  EXPECT_EQ(reason("base_link", "bracket"), AllowedReason::kAdjacent);
  EXPECT_EQ(reason("base_link", "foot"), AllowedReason::kAdjacent);
  EXPECT_EQ(reason("link_1", "bracket"), AllowedReason::kAlways);
  EXPECT_EQ(reason("link_2", "bracket"), AllowedReason::kNever);
  EXPECT_EQ(reason("link_1", "foot"), AllowedReason::kNever);
  EXPECT_EQ(reason("link_2", "foot"), AllowedReason::kNever);
  EXPECT_EQ(reason("bracket", "foot"), AllowedReason::kNever);
  EXPECT_EQ(reason("base_link", "link_2"), AllowedReason::kNotAllowed);
  EXPECT_EQ(acm.count(), 9);
  EXPECT_EQ(acm.count(AllowedReason::kAdjacent), 4);
  // The sampling saw what the geometry says: the arm reaches the base for joint_2 in about
  // [1.03, 2.11] of [-2.5, 2.5] (22 %); the bracket is inside the column always.
  const int n = acm.size();
  const auto seen = [&](const char* a, const char* b) {
    return report.collisions[static_cast<size_t>(acm.find(a) * n + acm.find(b))];
  };
  EXPECT_EQ(report.samples, 2000);
  EXPECT_NEAR(seen("base_link", "link_2") / 2000.0, 0.216, 0.04);
  EXPECT_EQ(seen("link_1", "bracket"), 2000);
  EXPECT_EQ(seen("link_2", "foot"), 0);

  // The model with the matrix checks the one remaining pair.
  const CollisionModel checked = model.withAllowedCollisions(acm);
  for (const auto& p : checked.selfCheckPairs()) {
    EXPECT_EQ(std::minmax(checked.shapes()[static_cast<size_t>(p.first)].link,
                          checked.shapes()[static_cast<size_t>(p.second)].link),
              std::minmax(checked.linkIndex("base_link"), checked.linkIndex("link_2")));
  }
  CollisionData data(checked);
  VectorXd q(2);
  q << 0.3, 1.5;  // the arm points down into the base
  EXPECT_TRUE(isInCollision(checked, data, q));
  q << 0.3, 0.5;
  EXPECT_FALSE(isInCollision(checked, data, q));
}

TEST(AllowedCollisionMatrix, DeterministicAndKeepsUserEntries) {
  const CollisionModel model = acmArm();
  AcmGenerationOptions options;
  options.samples = 300;
  Rng a(1), b(1);
  EXPECT_EQ(generateAllowedCollisionMatrix(model, a, options),
            generateAllowedCollisionMatrix(model, b, options));
  AllowedCollisionMatrix user = model.allowedCollisions();
  user.set("base_link", "link_2", AllowedReason::kUser);
  Rng c(1);
  const AllowedCollisionMatrix acm =
      generateAllowedCollisionMatrix(model.withAllowedCollisions(user), c, options);
  EXPECT_EQ(acm.reason(acm.find("base_link"), acm.find("link_2")), AllowedReason::kUser);
  options.allow_never = false;
  Rng d(1);
  const AllowedCollisionMatrix no_never = generateAllowedCollisionMatrix(model, d, options);
  EXPECT_EQ(no_never.count(AllowedReason::kNever), 0);
  EXPECT_EQ(no_never.count(AllowedReason::kAlways), 1);
  options.samples = 0;
  EXPECT_THROW(generateAllowedCollisionMatrix(model, d, options), std::invalid_argument);
}

TEST(AllowedCollisionMatrix, AFilesPairsAddToTheAdjacentOnes) {
  const CollisionModel model = acmArm();
  const AllowedCollisionMatrix& adjacent = model.allowedCollisions();
  ASSERT_GT(adjacent.count(), 0);
  // A file listing one pair, not adjacent: read alone it drops the adjacent pairs.
  const AllowedCollisionMatrix file =
      parseAllowedCollisionMatrix("cyclik_acm 1\nallow base_link link_2 never\n", model);
  EXPECT_EQ(file.count(), 1);
  const AllowedCollisionMatrix merged = mergeAllowedCollisions(adjacent, file);
  EXPECT_EQ(merged.count(), adjacent.count() + 1);
  EXPECT_EQ(merged.count(AllowedReason::kAdjacent), adjacent.count());
  EXPECT_EQ(merged.reason(merged.find("base_link"), merged.find("link_2")), AllowedReason::kNever);
  // A pair both allow keeps the first matrix's reason.
  AllowedCollisionMatrix again = file;
  again.set("base_link", "link_1", AllowedReason::kUser);  // adjacent
  EXPECT_EQ(mergeAllowedCollisions(merged, again).count(), merged.count());
  EXPECT_EQ(mergeAllowedCollisions(merged, again).count(AllowedReason::kAdjacent),
            adjacent.count());
  EXPECT_THROW(mergeAllowedCollisions(merged, AllowedCollisionMatrix({"a", "b"})),
               std::invalid_argument);
}

TEST(AllowedCollisionMatrix, FileRoundTrip) {
  const CollisionModel model = acmArm();
  Rng rng(7);
  AcmGenerationOptions options;
  options.samples = 500;
  AllowedCollisionMatrix acm = generateAllowedCollisionMatrix(model, rng, options);
  acm.set("base_link", "link_2", AllowedReason::kUser);
  const std::string text = formatAllowedCollisionMatrix(acm, model.robotName());
  EXPECT_THAT(text, HasSubstr("cyclik_acm 1\nrobot acm_arm\n"));
  EXPECT_THAT(text, HasSubstr("allow bracket link_1 always\n"));
  EXPECT_THAT(text, HasSubstr("allow base_link link_2 user\n"));
  EXPECT_EQ(parseAllowedCollisionMatrix(text, model), acm);

  const test::ScratchDir scratch("acm_test");
  const std::string path = scratch.file("arm.acm");
  saveAllowedCollisionMatrix(acm, model.robotName(), path);
  EXPECT_EQ(loadAllowedCollisionMatrix(path, model), acm);

  // Comments, blank lines, tabs, either order of a pair, links without geometry.
  const AllowedCollisionMatrix hand_written = parseAllowedCollisionMatrix(
      "# hand written\n\ncyclik_acm 1   # version\nallow\tfoot base_link adjacent\n"
      "allow mount tool0 user\n",
      model);
  EXPECT_EQ(hand_written.count(), 1);
  EXPECT_EQ(hand_written.reason(hand_written.find("base_link"), hand_written.find("foot")),
            AllowedReason::kAdjacent);
}

TEST(AllowedCollisionMatrix, FileErrors) {
  const CollisionModel model = acmArm();
  for (const auto& [text, element, message] : {
           std::tuple<std::string, std::string, std::string>{"", "line 1", "is empty"},
           {"allow a b user\n", "line 1", "does not start with 'cyclik_acm 1'"},
           {"# c\ncyclik_acm 2\n", "line 2", "unsupported format version '2'"},
           {"cyclik_acm 1\nrobot panda\n", "line 2", "is for robot 'panda'"},
           {"cyclik_acm 1\nrobot acm_arm\nrobot acm_arm\n", "line 3", "second 'robot'"},
           {"cyclik_acm 1\ndisallow link_1 link_2 user\n", "line 2", "unknown entry 'disallow'"},
           {"cyclik_acm 1\nallow link_1 link_2\n", "line 2", "two links and a reason"},
           {"cyclik_acm 1\nallow link_1 link_2 sometimes\n", "line 2", "unknown reason"},
           {"cyclik_acm 1\nallow link_1 link_1 user\n", "line 2", "paired with itself"},
           {"cyclik_acm 1\n\nallow link_1 gripper user\n", "line 3, link 'gripper'",
            "has no link 'gripper'"},
       }) {
    const auto e = errorOf([&] { parseAllowedCollisionMatrix(text, model, "arm.acm"); });
    ASSERT_TRUE(e) << text;
    EXPECT_EQ(e->file(), "arm.acm") << text;
    EXPECT_EQ(e->element(), element) << text;
    EXPECT_THAT(e->what(), HasSubstr(message)) << text;
  }
  const auto missing = errorOf([&] { loadAllowedCollisionMatrix(kDataDir + "/none.acm", model); });
  ASSERT_TRUE(missing);
  EXPECT_THAT(missing->what(), HasSubstr("cannot open"));
  AllowedCollisionMatrix spaced({"a b", "c"});
  spaced.set(0, 1, AllowedReason::kUser);
  EXPECT_THROW(formatAllowedCollisionMatrix(spaced, "r"), std::invalid_argument);
  EXPECT_THROW(AllowedCollisionMatrix({"a", "a"}), std::invalid_argument);
  EXPECT_THROW(spaced.set(0, 0, AllowedReason::kUser), std::invalid_argument);
}

TEST(AllowedCollisionMatrix, PandaSampling) {
  const test::SharedRobot panda = test::loadPanda();
  const CollisionModel model = buildCollisionModel(panda.kinematics, panda.geometry);
  Rng rng(1);
  AcmGenerationOptions options;
  options.samples = 1000;
  const AllowedCollisionMatrix acm = generateAllowedCollisionMatrix(model, rng, options);
  const auto reason = [&](const char* a, const char* b) {
    return acm.reason(acm.find(a), acm.find(b));
  };
  // 10 pairs joined by a joint; panda_link7 and panda_hand through panda_link8 (no geometry).
  EXPECT_EQ(acm.count(AllowedReason::kAdjacent), 10);
  EXPECT_EQ(reason("panda_link7", "panda_hand"), AllowedReason::kAdjacent);
  EXPECT_EQ(reason("panda_hand", "panda_leftfinger"), AllowedReason::kAdjacent);
  // Closed fingers touch always; the wrist links fold onto each other sometimes.
  EXPECT_EQ(reason("panda_leftfinger", "panda_rightfinger"), AllowedReason::kAlways);
  EXPECT_EQ(reason("panda_link5", "panda_link7"), AllowedReason::kNotAllowed);
  EXPECT_EQ(reason("panda_link5", "panda_hand"), AllowedReason::kNotAllowed);
  EXPECT_EQ(reason("panda_link0", "panda_hand"), AllowedReason::kNotAllowed);
  // Links two apart along the arm never meet.
  EXPECT_EQ(reason("panda_link0", "panda_link2"), AllowedReason::kNever);
}

}  // namespace
}  // namespace cyclik
