#pragma once

// A reference collision check written independently of cyclik::collision's query code, used by
// the tests (to check results) and by the benchmark (as the naive all-pairs check): every pair
// of robot shapes on different links and every robot shape against every obstacle, through
// FCL's narrow phase on the shared geometries directly, with poses computed here from the URDF
// description (forward kinematics, branch joints, <collision> origins). No broadphase, no AABB
// culling, no pair list; the only filter is the set of link pairs the caller says to skip.

#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/kinematics/kinematic_data.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/urdf/urdf_collision.hpp"

namespace cyclik::test {

class ReferenceCheck {
 public:
  /// skip(a, b): true for link pairs (indices into model.links()) not to check. Obstacles'
  /// allowed_links are honoured.
  ReferenceCheck(const CollisionModel& model, const RobotGeometry& description,
                 const CollisionWorld& world, std::function<bool(int, int)> skip)
      : model_(model.kinematics()),
        data_(model.kinematics()),
        world_(world),
        X_WB_(description.X_WB),
        X_WN_(description.X_WN),
        anchor_frame_(description.anchor_frame) {
    for (const RobotShape& s : model.shapes()) {
      const std::string& name = model.link(s.link).name;
      const LinkGeometry* link = nullptr;
      for (const LinkGeometry& l : description.links) {
        if (l.link == name) link = &l;
      }
      if (link == nullptr) throw std::runtime_error("no description of link " + name);
      Shape shape;
      shape.link = s.link;
      shape.description = link;
      shape.X_LS = link->elements.at(static_cast<size_t>(s.element)).X_LS;
      shape.geometry = s.geometry.get();
      shapes_.push_back(shape);
    }
    const int n = static_cast<int>(model.links().size());
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) skip_.push_back(a == b || skip(a, b));
    }
    num_links_ = n;
    for (int j = 0; j < world.size(); ++j) {
      std::vector<bool> allowed(static_cast<size_t>(n), false);
      for (const std::string& name : world.obstacle(j).allowed_links) {
        const int l = model.findLink(name);
        if (l >= 0) allowed[static_cast<size_t>(l)] = true;
      }
      allowed_.push_back(allowed);
    }
    poses_.resize(shapes_.size());
  }

  /// The pairs of bodies in collision at q, each once: (link, link) with the names in link
  /// order, or (link, "obstacle NAME"). If `stop_at_first`, at most one.
  std::vector<std::pair<std::string, std::string>> collisions(const CollisionModel& model,
                                                              const VectorXd& q,
                                                              bool stop_at_first = false) {
    std::set<std::pair<std::string, std::string>> found;
    std::vector<std::pair<std::string, std::string>> list;
    const auto add = [&](std::string a, std::string b) {
      if (found.emplace(a, b).second) list.emplace_back(std::move(a), std::move(b));
    };
    place(q);
    for (size_t i = 0; i < shapes_.size(); ++i) {
      for (size_t j = i + 1; j < shapes_.size(); ++j) {
        const int a = std::min(shapes_[i].link, shapes_[j].link);
        const int b = std::max(shapes_[i].link, shapes_[j].link);
        if (skip_[static_cast<size_t>(a * num_links_ + b)]) continue;
        if (collide(shapes_[i].geometry, poses_[i], shapes_[j].geometry, poses_[j])) {
          add(model.link(a).name, model.link(b).name);
          if (stop_at_first) return list;
        }
      }
    }
    for (size_t i = 0; i < shapes_.size(); ++i) {
      for (int k = 0; k < world_.size(); ++k) {
        if (allowed_[static_cast<size_t>(k)][static_cast<size_t>(shapes_[i].link)]) continue;
        if (collide(shapes_[i].geometry, poses_[i], world_.geometry(k).get(),
                    world_.obstacle(k).X_BO)) {
          add(model.link(shapes_[i].link).name, "obstacle " + world_.obstacle(k).name);
          if (stop_at_first) return list;
        }
      }
    }
    return list;
  }

  bool inCollision(const CollisionModel& model, const VectorXd& q) {
    return !collisions(model, q, true).empty();
  }

  /// The naive check of the benchmark: every shape pair and every shape-obstacle pair through
  /// the narrow phase (none skipped), the skip set applied to the results only; stops at the
  /// first collision that counts.
  bool naiveInCollision(const VectorXd& q) {
    place(q);
    for (size_t i = 0; i < shapes_.size(); ++i) {
      for (size_t j = i + 1; j < shapes_.size(); ++j) {
        const int a = shapes_[i].link;
        const int b = shapes_[j].link;
        if (a == b) continue;
        if (collide(shapes_[i].geometry, poses_[i], shapes_[j].geometry, poses_[j]) &&
            !skip_[static_cast<size_t>(a * num_links_ + b)]) {
          return true;
        }
      }
    }
    for (size_t i = 0; i < shapes_.size(); ++i) {
      for (int k = 0; k < world_.size(); ++k) {
        if (collide(shapes_[i].geometry, poses_[i], world_.geometry(k).get(),
                    world_.obstacle(k).X_BO) &&
            !allowed_[static_cast<size_t>(k)][static_cast<size_t>(shapes_[i].link)]) {
          return true;
        }
      }
    }
    return false;
  }

  /// The naive distance of the benchmark: the distance of every shape pair (self) or every
  /// shape-obstacle pair (world) through FCL (its own GJK; spheres next to meshes as ellipsoids,
  /// FCL 0.7's mesh-sphere distance being 0), the minimum over those the skip set (and the
  /// obstacles' allowed links) leave. 0 when touching.
  double naiveDistance(const VectorXd& q, bool self, bool world) {
    place(q);
    double best = std::numeric_limits<double>::infinity();
    if (self) {
      for (size_t i = 0; i < shapes_.size(); ++i) {
        for (size_t j = i + 1; j < shapes_.size(); ++j) {
          const int a = shapes_[i].link;
          const int b = shapes_[j].link;
          if (a == b) continue;
          const double d = distance(shapes_[i].geometry, poses_[i], shapes_[j].geometry, poses_[j]);
          if (!skip_[static_cast<size_t>(a * num_links_ + b)]) best = std::min(best, d);
        }
      }
    }
    if (world) {
      for (size_t i = 0; i < shapes_.size(); ++i) {
        for (int k = 0; k < world_.size(); ++k) {
          const double d = distance(shapes_[i].geometry, poses_[i], world_.geometry(k).get(),
                                    world_.obstacle(k).X_BO);
          if (!allowed_[static_cast<size_t>(k)][static_cast<size_t>(shapes_[i].link)]) {
            best = std::min(best, d);
          }
        }
      }
    }
    return best;
  }

  /// X_WG of every shape at q in the URDF root's frame W, computed from the description: the
  /// base B at X_WB (or, anchored, at X_WN X_BN(q)^-1).
  void place(const VectorXd& q) {
    forwardKinematics(model_, data_, q);
    const Isometry3d X_WB =
        anchor_frame_ >= 0 ? X_WN_ * framePlacement(model_, data_, anchor_frame_).inverse() : X_WB_;
    for (size_t i = 0; i < shapes_.size(); ++i) {
      const LinkGeometry& link = *shapes_[i].description;
      Isometry3d X = X_WB * framePlacement(model_, data_, link.frame);
      for (const BranchJoint& b : link.branch) {
        const double value =
            b.actuator >= 0 ? b.multiplier * data_.theta[b.actuator] + b.offset : b.value;
        X = X * b.X_PJ * motionTransform(b.motion, value);
      }
      poses_[i] = X * link.X_ML * shapes_[i].X_LS;
    }
  }

  const std::vector<Isometry3d>& poses() const { return poses_; }

 private:
  struct Shape {
    int link = 0;
    const LinkGeometry* description = nullptr;
    Isometry3d X_LS = Isometry3d::Identity();
    const fcl::CollisionGeometryd* geometry = nullptr;
  };

  static const fcl::CollisionGeometryd* forDistance(const fcl::CollisionGeometryd* g,
                                                    const fcl::CollisionGeometryd* other,
                                                    fcl::Ellipsoidd& substitute) {
    if (g->getNodeType() != fcl::GEOM_SPHERE || other->getObjectType() != fcl::OT_BVH) return g;
    const double r = static_cast<const fcl::Sphered*>(g)->radius;
    substitute = fcl::Ellipsoidd(r, r, r);
    return &substitute;
  }

  double distance(const fcl::CollisionGeometryd* a, const Isometry3d& X_a,
                  const fcl::CollisionGeometryd* b, const Isometry3d& X_b) {
    fcl::Ellipsoidd sa(1, 1, 1), sb(1, 1, 1);
    fcl::DistanceRequestd request;
    request.gjk_solver_type = fcl::GST_INDEP;
    fcl::DistanceResultd result;
    const double d =
        fcl::distance(forDistance(a, b, sa), X_a, forDistance(b, a, sb), X_b, request, result);
    return d > 0.0 ? d : 0.0;
  }

  bool collide(const fcl::CollisionGeometryd* a, const Isometry3d& X_a,
               const fcl::CollisionGeometryd* b, const Isometry3d& X_b) {
    result_.clear();
    fcl::collide(a, X_a, b, X_b, request_, result_);
    return result_.isCollision();
  }

  const KinematicModel& model_;
  KinematicData data_;
  CollisionWorld world_;  // a copy (the geometry is shared)
  Isometry3d X_WB_, X_WN_;
  int anchor_frame_ = -1;
  std::vector<Shape> shapes_;
  std::vector<bool> skip_;
  int num_links_ = 0;
  std::vector<std::vector<bool>> allowed_;
  std::vector<Isometry3d> poses_;
  fcl::CollisionRequestd request_;
  fcl::CollisionResultd result_;
};

/// The pairs a reference check skips so as to check, too, the pairs the matrix's sampling found
/// never in collision: only adjacent links and links always in contact.
inline std::function<bool(int, int)> adjacentOrAlwaysInContact(const AllowedCollisionMatrix& acm) {
  return [&acm](int a, int b) {
    const AllowedReason r = acm.reason(a, b);
    return r == AllowedReason::kAdjacent || r == AllowedReason::kAlways;
  };
}

}  // namespace cyclik::test
