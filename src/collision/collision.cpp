#include "cyclik/collision/collision.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "internal.hpp"

namespace cyclik {

// ----------------------------------------------------------------------------------------------
// CollisionData

std::vector<std::uint8_t> internal::allowedLinksTable(const CollisionModel& model,
                                                      const CollisionWorld& world) {
  const size_t links = model.links().size();
  std::vector<std::uint8_t> allowed(static_cast<size_t>(world.size()) * links, 0);
  for (int j = 0; j < world.size(); ++j) {
    const Obstacle& o = world.obstacle(j);
    for (const std::string& name : o.allowed_links) {
      const int link = model.findLink(name);
      if (link < 0) {
        if (model.isUrdfLink(name)) continue;  // a link without geometry touches nothing
        throw Error(
            world.source(), "obstacle '" + o.name + "'",
            "allowed link '" + name + "' is not a link of robot '" + model.robotName() + "'");
      }
      allowed[static_cast<size_t>(j) * links + static_cast<size_t>(link)] = 1;
    }
  }
  return allowed;
}

CollisionData::Impl::Impl(const CollisionModel& m)
    : model(&m),
      kinematics(m.kinematics()),
      ik_start(m.kinematics().nq()),
      ik_best(m.kinematics().nq()) {
  const auto& shapes = m.shapes();
  robot.reserve(shapes.size());
  for (size_t i = 0; i < shapes.size(); ++i) {
    robot.push_back(std::make_unique<internal::FclObject>(shapes[i].geometry,
                                                          internal::robotTag(static_cast<int>(i))));
  }
  X_BL.assign(m.links().size(), Isometry3d::Identity());
  const size_t n = m.links().size();
  link_pair_seen.assign(n * n, 0);
  pair_order.reserve(m.selfCheckPairs().size());
  ik_attempt.q = VectorXd::Zero(m.kinematics().nq());
  request = fcl::CollisionRequestd();  // first contact only, no contact points
  distance_request = fcl::DistanceRequestd();
  // FCL 0.7's libccd GJK distance stops at a vertex pair for polytopes (box-box: 0.277 for a true
  // 0.259); FCL's own GJK is exact on the analytic cases of the tests.
  distance_request.gjk_solver_type = fcl::GST_INDEP;
  forwardKinematics(m.kinematics(), kinematics, VectorXd::Zero(m.kinematics().nq()));
}

CollisionData::CollisionData(const CollisionModel& model, const CollisionWorld& world)
    : impl_(std::make_unique<Impl>(model)) {
  setWorld(model, world);
}

CollisionData::~CollisionData() = default;
CollisionData::CollisionData(CollisionData&&) noexcept = default;
CollisionData& CollisionData::operator=(CollisionData&&) noexcept = default;

void CollisionData::setWorld(const CollisionModel& model, const CollisionWorld& world) {
  Impl& d = *impl_;
  if (d.model != &model) {
    throw std::invalid_argument("CollisionData::setWorld: the data was made for another model");
  }
  const size_t links = model.links().size();
  // Check first, then replace: a bad world leaves the data as it was.
  std::vector<std::uint8_t> allowed = internal::allowedLinksTable(model, world);
  d.manager.clear();
  d.world.clear();
  d.obstacle_names.clear();
  d.obstacle_is_mesh.clear();
  d.allowed = std::move(allowed);
  std::vector<fcl::CollisionObjectd*> objects;
  for (int j = 0; j < world.size(); ++j) {
    auto object = std::make_unique<internal::FclObject>(world.geometry(j), internal::worldTag(j));
    object->setPose(world.obstacle(j).X_BO);
    objects.push_back(object.get());
    d.world.push_back(std::move(object));
    d.obstacle_names.push_back(world.obstacle(j).name);
    d.obstacle_is_mesh.push_back(world.obstacle(j).shape.type == ShapeType::kMesh);
  }
  if (!objects.empty()) d.manager.registerObjects(objects);
  d.manager.setup();
  d.obstacle_pair_seen.assign(links * static_cast<size_t>(world.size()), 0);
}

int CollisionData::numObstacles() const { return static_cast<int>(impl_->world.size()); }

const std::string& CollisionData::obstacleName(int i) const {
  return impl_->obstacle_names.at(static_cast<size_t>(i));
}

KinematicData& CollisionData::kinematics() { return impl_->kinematics; }

// ----------------------------------------------------------------------------------------------
// Queries

namespace {

using internal::CollisionDataImpl;
using internal::FclObject;

void checkData(const CollisionModel& model, const CollisionData& data) {
  if (internal::impl(data).model != &model) {
    throw std::invalid_argument("the CollisionData was made for another CollisionModel");
  }
}

bool overlap(const fcl::AABBd& a, const fcl::AABBd& b) {
  return a.min_.x() <= b.max_.x() && b.min_.x() <= a.max_.x() && a.min_.y() <= b.max_.y() &&
         b.min_.y() <= a.max_.y() && a.min_.z() <= b.max_.z() && b.min_.z() <= a.max_.z();
}

/// Narrow phase of two placed objects.
bool collide(CollisionDataImpl& d, const fcl::CollisionObjectd* a, const fcl::CollisionObjectd* b) {
  d.result.clear();
  fcl::collide(a, b, d.request, d.result);
  return d.result.isCollision();
}

struct WorldContext {
  CollisionDataImpl* data;
  int shape;  // the robot shape queried
  int link;   // its link
  bool hit = false;
  bool collect = false;  // record every obstacle instead of stopping
  std::vector<CollisionPair>* pairs = nullptr;
};

bool worldCollisionCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
  auto* ctx = static_cast<WorldContext*>(cdata);
  const auto* a = static_cast<const FclObject*>(o1);
  const auto* b = static_cast<const FclObject*>(o2);
  const FclObject* obstacle = internal::isWorldTag(a->tag()) ? a : b;
  const FclObject* robot = obstacle == a ? b : a;
  const int j = internal::tagIndex(obstacle->tag());
  if (ctx->data->obstacleAllows(j, ctx->link)) return false;
  if (ctx->collect) {
    const size_t seen =
        static_cast<size_t>(ctx->link) * ctx->data->world.size() + static_cast<size_t>(j);
    if (ctx->data->obstacle_pair_seen[seen] != 0) return false;
    if (!collide(*ctx->data, robot, obstacle)) return false;
    ctx->data->obstacle_pair_seen[seen] = 1;
    ctx->hit = true;
    return false;
  }
  if (!collide(*ctx->data, robot, obstacle)) return false;
  ctx->hit = true;
  return true;  // stop
}

/// X_BG of every robot shape into its FCL object.
void place(const CollisionModel& model, CollisionDataImpl& d, const KinematicData& kd) {
  if (static_cast<int>(kd.X_BM.size()) != model.kinematics().numActuators() ||
      kd.theta.size() != model.kinematics().numActuators()) {
    throw std::invalid_argument("the KinematicData does not belong to the model of robot '" +
                                model.robotName() + "'");
  }
  const auto& links = model.links();
  for (size_t l = 0; l < links.size(); ++l) {
    if (links[l].driven_branch) {
      d.X_BL[l] = internal::linkInBase(model, kd, static_cast<int>(l));
    }
  }
  const auto& shapes = model.shapes();
  // The world frame W is not the base when the base stands elsewhere in the URDF's tree, or
  // moves with q (an anchored model, a chain through a common ancestor).
  const bool placed = !model.baseIsWorld();
  const Isometry3d X_WB = placed ? worldFromBase(model, kd) : Isometry3d::Identity();
  for (size_t i = 0; i < shapes.size(); ++i) {
    const int l = shapes[i].link;
    Isometry3d X_BG;
    if (links[static_cast<size_t>(l)].driven_branch) {
      X_BG = d.X_BL[static_cast<size_t>(l)] * shapes[i].X_LS;
    } else {
      const int a = model.actuatorOf(static_cast<int>(i));
      const Isometry3d& X_MS = model.shapeInActuator(static_cast<int>(i));
      X_BG = a < 0 ? X_MS : kd.X_BM[static_cast<size_t>(a)] * X_MS;
    }
    d.robot[i]->setPose(placed ? X_WB * X_BG : X_BG);
  }
}

bool selfCollision(const CollisionModel& model, CollisionDataImpl& d) {
  for (const auto& p : model.selfCheckPairs()) {
    const FclObject* a = d.robot[static_cast<size_t>(p.first)].get();
    const FclObject* b = d.robot[static_cast<size_t>(p.second)].get();
    if (!overlap(a->getAABB(), b->getAABB())) continue;
    if (collide(d, a, b)) return true;
  }
  return false;
}

bool worldCollision(const CollisionModel& model, CollisionDataImpl& d) {
  if (d.world.empty()) return false;
  for (size_t i = 0; i < d.robot.size(); ++i) {
    WorldContext ctx{&d, static_cast<int>(i), model.shapes()[i].link};
    d.manager.collide(d.robot[i].get(), &ctx, worldCollisionCallback);
    if (ctx.hit) return true;
  }
  return false;
}

}  // namespace

bool internal::linkPairInCollision(const CollisionModel& model, CollisionData& data, int link,
                                   int other, bool world) {
  CollisionDataImpl& d = internal::impl(data);
  const auto& shapes = model.shapes();
  if (world) {
    if (d.obstacleAllows(other, link)) return false;
    const FclObject* o = d.world[static_cast<size_t>(other)].get();
    for (size_t i = 0; i < shapes.size(); ++i) {
      if (shapes[i].link != link) continue;
      const FclObject* r = d.robot[i].get();
      if (overlap(r->getAABB(), o->getAABB()) && collide(d, r, o)) return true;
    }
    return false;
  }
  for (const auto& p : model.selfCheckPairs()) {
    const int la = shapes[static_cast<size_t>(p.first)].link;
    const int lb = shapes[static_cast<size_t>(p.second)].link;
    if (!((la == link && lb == other) || (la == other && lb == link))) continue;
    const FclObject* a = d.robot[static_cast<size_t>(p.first)].get();
    const FclObject* b = d.robot[static_cast<size_t>(p.second)].get();
    if (overlap(a->getAABB(), b->getAABB()) && collide(d, a, b)) return true;
  }
  return false;
}

void updatePlacements(const CollisionModel& model, CollisionData& data,
                      const KinematicData& kinematic_data) {
  checkData(model, data);
  place(model, internal::impl(data), kinematic_data);
}

bool isInCollision(const CollisionModel& model, CollisionData& data,
                   const KinematicData& kinematic_data, const CollisionScope& scope) {
  checkData(model, data);
  CollisionDataImpl& d = internal::impl(data);
  place(model, d, kinematic_data);
  if (scope.self && selfCollision(model, d)) return true;
  return scope.world && worldCollision(model, d);
}

bool isInCollision(const CollisionModel& model, CollisionData& data,
                   const Eigen::Ref<const VectorXd>& q, const CollisionScope& scope) {
  checkData(model, data);
  forwardKinematics(model.kinematics(), data.kinematics(), q);
  return isInCollision(model, data, data.kinematics(), scope);
}

int collidingPairs(const CollisionModel& model, CollisionData& data,
                   const KinematicData& kinematic_data, std::vector<CollisionPair>& pairs,
                   const CollisionScope& scope) {
  checkData(model, data);
  CollisionDataImpl& d = internal::impl(data);
  place(model, d, kinematic_data);
  pairs.clear();
  const size_t n = model.links().size();
  if (scope.self) {
    std::fill(d.link_pair_seen.begin(), d.link_pair_seen.end(), 0);
    for (const auto& p : model.selfCheckPairs()) {
      const int la = model.shapes()[static_cast<size_t>(p.first)].link;
      const int lb = model.shapes()[static_cast<size_t>(p.second)].link;
      const int lo = std::min(la, lb);
      const int hi = std::max(la, lb);
      std::uint8_t& seen = d.link_pair_seen[static_cast<size_t>(lo) * n + static_cast<size_t>(hi)];
      if (seen != 0) continue;
      const FclObject* a = d.robot[static_cast<size_t>(p.first)].get();
      const FclObject* b = d.robot[static_cast<size_t>(p.second)].get();
      if (!overlap(a->getAABB(), b->getAABB()) || !collide(d, a, b)) continue;
      seen = 1;
    }
    for (size_t a = 0; a < n; ++a) {
      for (size_t b = a + 1; b < n; ++b) {
        if (d.link_pair_seen[a * n + b] != 0) {
          pairs.push_back(CollisionPair{static_cast<int>(a), static_cast<int>(b), false});
        }
      }
    }
  }
  if (scope.world && !d.world.empty()) {
    std::fill(d.obstacle_pair_seen.begin(), d.obstacle_pair_seen.end(), 0);
    for (size_t i = 0; i < d.robot.size(); ++i) {
      WorldContext ctx{&d, static_cast<int>(i), model.shapes()[i].link};
      ctx.collect = true;
      d.manager.collide(d.robot[i].get(), &ctx, worldCollisionCallback);
    }
    const size_t m = d.world.size();
    for (size_t l = 0; l < n; ++l) {
      for (size_t j = 0; j < m; ++j) {
        if (d.obstacle_pair_seen[l * m + j] != 0) {
          pairs.push_back(CollisionPair{static_cast<int>(l), static_cast<int>(j), true});
        }
      }
    }
  }
  return static_cast<int>(pairs.size());
}

std::vector<CollisionPair> collidingPairs(const CollisionModel& model, CollisionData& data,
                                          const Eigen::Ref<const VectorXd>& q,
                                          const CollisionScope& scope) {
  checkData(model, data);
  forwardKinematics(model.kinematics(), data.kinematics(), q);
  std::vector<CollisionPair> pairs;
  collidingPairs(model, data, data.kinematics(), pairs, scope);
  return pairs;
}

// ----------------------------------------------------------------------------------------------
// Distance

namespace {

bool isMesh(const fcl::CollisionGeometryd& g) { return g.getObjectType() == fcl::OT_BVH; }

/// FCL 0.7's mesh-sphere distance returns 0 at any separation; an ellipsoid with three equal
/// radii is exact and handled by the general mesh-shape path.
const fcl::CollisionGeometryd* distanceGeometry(const fcl::CollisionGeometryd& g,
                                                const fcl::CollisionGeometryd& other,
                                                fcl::Ellipsoidd& substitute) {
  if (g.getNodeType() == fcl::GEOM_SPHERE && isMesh(other)) {
    const double r = static_cast<const fcl::Sphered&>(g).radius;
    substitute = fcl::Ellipsoidd(r, r, r);
    return &substitute;
  }
  return &g;
}

/// Distance of two placed objects (0 when touching or penetrating); nearest points in B.
double pairDistance(CollisionDataImpl& d, const fcl::CollisionObjectd& a,
                    const fcl::CollisionObjectd& b, bool nearest_points, Vector3d& p_a,
                    Vector3d& p_b) {
  fcl::Ellipsoidd substitute_a(1, 1, 1);
  fcl::Ellipsoidd substitute_b(1, 1, 1);
  const fcl::CollisionGeometryd& ga = *a.collisionGeometry();
  const fcl::CollisionGeometryd& gb = *b.collisionGeometry();
  const fcl::CollisionGeometryd* da = distanceGeometry(ga, gb, substitute_a);
  const fcl::CollisionGeometryd* db = distanceGeometry(gb, ga, substitute_b);
  d.distance_request.enable_nearest_points = nearest_points;
  d.distance_result.clear();
  // FCL 0.7 computes a shape-mesh distance as mesh-shape and does not swap the nearest points
  // back: put the mesh first here and swap them ourselves.
  const bool swap = !isMesh(*da) && isMesh(*db);
  const double distance = swap ? fcl::distance(db, b.getTransform(), da, a.getTransform(),
                                               d.distance_request, d.distance_result)
                               : fcl::distance(da, a.getTransform(), db, b.getTransform(),
                                               d.distance_request, d.distance_result);
  if (!(distance > 0.0)) return 0.0;
  if (nearest_points) {
    p_a = d.distance_result.nearest_points[swap ? 1 : 0];
    p_b = d.distance_result.nearest_points[swap ? 0 : 1];
  }
  return distance;
}

struct WorldDistanceContext {
  CollisionDataImpl* data;
  int link;
  const DistanceOptions* options;
  DistanceResult* best;
};

bool worldDistanceCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata,
                           double& dist) {
  auto* ctx = static_cast<WorldDistanceContext*>(cdata);
  const auto* a = static_cast<const FclObject*>(o1);
  const auto* b = static_cast<const FclObject*>(o2);
  const FclObject* obstacle = internal::isWorldTag(a->tag()) ? a : b;
  const FclObject* robot = obstacle == a ? b : a;
  const int j = internal::tagIndex(obstacle->tag());
  DistanceResult& best = *ctx->best;
  if (!ctx->data->obstacleAllows(j, ctx->link) &&
      robot->getAABB().distance(obstacle->getAABB()) < best.distance) {
    Vector3d p_r, p_o;
    const double distance =
        pairDistance(*ctx->data, *robot, *obstacle, ctx->options->nearest_points, p_r, p_o);
    if (distance < best.distance) {
      best.distance = distance;
      best.pair = CollisionPair{ctx->link, j, true};
      best.p_B1 = p_r;
      best.p_B2 = p_o;
    }
  }
  dist = std::min(dist, best.distance);
  return best.distance <= 0.0;  // stop once touching
}

}  // namespace

DistanceResult minimumWorldDistance(const CollisionModel& model, CollisionData& data,
                                    const KinematicData& kinematic_data,
                                    const DistanceOptions& options) {
  checkData(model, data);
  CollisionDataImpl& d = internal::impl(data);
  place(model, d, kinematic_data);
  DistanceResult best;
  if (d.world.empty()) return best;
  for (size_t i = 0; i < d.robot.size() && best.distance > 0.0; ++i) {
    WorldDistanceContext ctx{&d, model.shapes()[i].link, &options, &best};
    d.manager.distance(d.robot[i].get(), &ctx, worldDistanceCallback);
  }
  if (best.distance <= 0.0) {
    best.p_B1.setZero();
    best.p_B2.setZero();
  }
  return best;
}

DistanceResult minimumSelfDistance(const CollisionModel& model, CollisionData& data,
                                   const KinematicData& kinematic_data,
                                   const DistanceOptions& options) {
  checkData(model, data);
  CollisionDataImpl& d = internal::impl(data);
  place(model, d, kinematic_data);
  DistanceResult best;
  const auto& pairs = model.selfCheckPairs();
  d.pair_order.clear();
  for (size_t k = 0; k < pairs.size(); ++k) {
    const FclObject& a = *d.robot[static_cast<size_t>(pairs[k].first)];
    const FclObject& b = *d.robot[static_cast<size_t>(pairs[k].second)];
    d.pair_order.emplace_back(a.getAABB().distance(b.getAABB()), static_cast<int>(k));
  }
  std::sort(d.pair_order.begin(), d.pair_order.end());
  for (const auto& [bound, k] : d.pair_order) {
    if (bound >= best.distance) break;  // sorted: no later pair can be nearer
    const auto& p = pairs[static_cast<size_t>(k)];
    Vector3d p_a, p_b;
    const double distance =
        pairDistance(d, *d.robot[static_cast<size_t>(p.first)],
                     *d.robot[static_cast<size_t>(p.second)], options.nearest_points, p_a, p_b);
    if (distance < best.distance) {
      const int la = model.shapes()[static_cast<size_t>(p.first)].link;
      const int lb = model.shapes()[static_cast<size_t>(p.second)].link;
      best.distance = distance;
      best.pair = CollisionPair{std::min(la, lb), std::max(la, lb), false};
      best.p_B1 = la < lb ? p_a : p_b;
      best.p_B2 = la < lb ? p_b : p_a;
      if (distance <= 0.0) break;
    }
  }
  if (best.distance <= 0.0) {
    best.p_B1.setZero();
    best.p_B2.setZero();
  }
  return best;
}

std::string pairName(const CollisionModel& model, const CollisionData& data,
                     const CollisionPair& pair) {
  const std::string first = model.link(pair.link).name;
  if (pair.world) return first + " / obstacle '" + data.obstacleName(pair.other) + "'";
  return first + " / " + model.link(pair.other).name;
}

}  // namespace cyclik
