#pragma once

/// Collision and distance queries of a robot against itself and its world.
///
/// Every query takes the state from a KinematicData on which forwardKinematics() was called
/// (or from q, computing forward kinematics into CollisionData::kinematics()). It places the
/// FCL objects (setTransform plus a tight world AABB: the local box rotated, not FCL's bounding
/// sphere), then:
/// - self collision: the model's selfCheckPairs() (pairs the allowed-collision matrix does not
///   allow), each culled by an AABB test before FCL's narrow phase;
/// - world: each robot shape against the world's broadphase manager (a dynamic AABB tree of
///   the obstacles), skipping the obstacle's allowed links.
/// Meshes are triangle surfaces: a shape entirely inside a closed mesh does not collide with it
/// (FCL 0.7); use primitives where volume matters.

#include <limits>
#include <string>
#include <vector>

#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/kinematics/kinematic_data.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik {

/// What a query looks at.
struct CollisionScope {
  bool self = true;   ///< robot links against each other
  bool world = true;  ///< robot links against the obstacles
};

/// Two bodies: robot link `link` (index into CollisionModel::links()) and either another link
/// (`world` false; then link < other) or obstacle `other` of the data's world.
struct CollisionPair {
  int link = -1;
  int other = -1;
  bool world = false;

  bool operator==(const CollisionPair& o) const {
    return link == o.link && other == o.other && world == o.world;
  }
};

/// The result of a distance query.
struct DistanceResult {
  /// The least distance (m) over the pairs looked at; 0 if some pair touches or penetrates (no
  /// penetration depth is computed); infinity if there was no pair to look at.
  double distance = std::numeric_limits<double>::infinity();
  CollisionPair pair;  ///< the pair it was found between
  /// The nearest points on the two bodies in the model's world frame W (the URDF root; if asked
  /// for and distance > 0).
  Vector3d p_B1 = Vector3d::Zero();
  Vector3d p_B2 = Vector3d::Zero();
};

/// Places the data's robot objects at the state of `kinematic_data` (the queries do this).
/// @throws std::invalid_argument if kinematic_data does not belong to model.kinematics().
void updatePlacements(const CollisionModel& model, CollisionData& data,
                      const KinematicData& kinematic_data);

/// True if some checked pair is in collision; stops at the first.
bool isInCollision(const CollisionModel& model, CollisionData& data,
                   const KinematicData& kinematic_data, const CollisionScope& scope = {});
/// The same at q (forward kinematics into data.kinematics()).
/// @throws std::invalid_argument if q.size() != nq.
bool isInCollision(const CollisionModel& model, CollisionData& data,
                   const Eigen::Ref<const VectorXd>& q, const CollisionScope& scope = {});

/// Every pair of bodies in collision (each once, links before obstacles, in index order).
/// Returns their number; `pairs` is cleared first.
int collidingPairs(const CollisionModel& model, CollisionData& data,
                   const KinematicData& kinematic_data, std::vector<CollisionPair>& pairs,
                   const CollisionScope& scope = {});
std::vector<CollisionPair> collidingPairs(const CollisionModel& model, CollisionData& data,
                                          const Eigen::Ref<const VectorXd>& q,
                                          const CollisionScope& scope = {});

/// Options of the distance queries.
struct DistanceOptions {
  bool nearest_points = false;  ///< fill DistanceResult::p_B1, p_B2
};

/// The clearance between the robot and the world: the least distance between a robot shape and
/// an obstacle (the obstacle's allowed links left out). AABB distances prune pairs that cannot
/// be nearer than the best found.
DistanceResult minimumWorldDistance(const CollisionModel& model, CollisionData& data,
                                    const KinematicData& kinematic_data,
                                    const DistanceOptions& options = {});
/// The least distance between robot links over the pairs self collision checks
/// (selfCheckPairs(): adjacent and other allowed pairs are left out).
DistanceResult minimumSelfDistance(const CollisionModel& model, CollisionData& data,
                                   const KinematicData& kinematic_data,
                                   const DistanceOptions& options = {});

/// "panda_link5 / panda_link7" or "panda_hand / obstacle 'shelf'".
std::string pairName(const CollisionModel& model, const CollisionData& data,
                     const CollisionPair& pair);

}  // namespace cyclik
