#include "cyclik/collision/collision_model.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/collision_geometry.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cyclik/collision/mesh_loader.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "internal.hpp"

namespace cyclik {

namespace internal {

namespace {

void checkPositive(double value, const char* what, const std::string& source,
                   const std::string& element) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream text;
    text << "the " << what << " " << value << " is not positive and finite";
    throw Error(source, element, text.str(), "sizes, radii, lengths and scales must be positive");
  }
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometryd> makePrimitive(const ShapeDescription& shape,
                                                       const std::string& source,
                                                       const std::string& element) {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  switch (shape.type) {
    case ShapeType::kBox:
      for (int k = 0; k < 3; ++k) checkPositive(shape.size[k], "box size", source, element);
      geometry = std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
      break;
    case ShapeType::kCylinder:
      checkPositive(shape.radius, "cylinder radius", source, element);
      checkPositive(shape.length, "cylinder length", source, element);
      geometry = std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
      break;
    case ShapeType::kSphere:
      checkPositive(shape.radius, "sphere radius", source, element);
      geometry = std::make_shared<fcl::Sphered>(shape.radius);
      break;
    case ShapeType::kMesh:
      throw Error(source, element, "a mesh is not a primitive");
  }
  geometry->computeLocalAABB();
  return geometry;
}

std::shared_ptr<fcl::CollisionGeometryd> MeshCache::get(const std::string& path,
                                                        const Vector3d& scale,
                                                        const std::string& source,
                                                        const std::string& element) {
  for (const Entry& e : entries_) {
    if (e.path == path && e.scale == scale) return e.geometry;
  }
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  try {
    geometry = loadMesh(path, scale);
  } catch (const Error& e) {
    throw Error(source, element, "mesh " + path + ": " + e.message(), e.hint());
  }
  entries_.push_back({path, scale, geometry});
  return geometry;
}

}  // namespace internal

namespace {

/// X_MF of a model frame: the frame in its actuator's moving frame (or in B).
const Frame& modelFrame(const KinematicModel& model, int frame) {
  return model.frames().at(static_cast<size_t>(frame));
}

/// The pose of the link in its chain frame F, branch joints at the values of kinematic_data
/// (or at their fixed values when theta is null).
Isometry3d linkInFrame(const CollisionLink& link, const VectorXd* theta) {
  Isometry3d X = Isometry3d::Identity();
  for (const BranchJoint& b : link.branch) {
    const double value = b.actuator >= 0 && theta != nullptr
                             ? b.multiplier * (*theta)[b.actuator] + b.offset
                             : b.value;
    X = X * b.X_PJ * motionTransform(b.motion, value);
  }
  return X * link.X_ML;
}

}  // namespace

int CollisionModel::findLink(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int CollisionModel::linkIndex(const std::string& name) const {
  const int i = findLink(name);
  if (i < 0) {
    throw std::invalid_argument("robot '" + robot_ + "' has no link with geometry named '" + name +
                                "'");
  }
  return i;
}

bool CollisionModel::isUrdfLink(const std::string& name) const {
  return std::binary_search(urdf_links_.begin(), urdf_links_.end(), name);
}

CollisionModel CollisionModel::withAllowedCollisions(const AllowedCollisionMatrix& acm) const {
  if (acm.size() != static_cast<int>(links_.size())) {
    throw std::invalid_argument("the allowed-collision matrix has " + std::to_string(acm.size()) +
                                " links, the model " + std::to_string(links_.size()));
  }
  for (size_t i = 0; i < links_.size(); ++i) {
    if (acm.links()[i] != links_[i].name) {
      throw std::invalid_argument("the allowed-collision matrix's link " + std::to_string(i) +
                                  " is '" + acm.links()[i] + "', the model's '" + links_[i].name +
                                  "'");
    }
  }
  CollisionModel copy = *this;
  copy.acm_ = acm;
  copy.updatePairs();
  return copy;
}

void CollisionModel::updatePairs() {
  self_pairs_.clear();
  for (size_t i = 0; i < shapes_.size(); ++i) {
    for (size_t j = i + 1; j < shapes_.size(); ++j) {
      const int a = shapes_[i].link;
      const int b = shapes_[j].link;
      if (a != b && !acm_.allowed(a, b)) {
        self_pairs_.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    }
  }
}

namespace {

/// The frame and actuator indices of a link description name parts of `kinematics`.
void checkIndices(const KinematicModel& kinematics, const RobotGeometry& geometry,
                  const LinkGeometry& g) {
  if (g.frame < 0 || g.frame >= static_cast<int>(kinematics.frames().size())) {
    throw Error(geometry.source, "link '" + g.link + "'",
                "the link's frame index is not a frame of the kinematic model");
  }
  for (const BranchJoint& b : g.branch) {
    if (b.actuator >= kinematics.numActuators()) {
      throw Error(geometry.source, "joint '" + b.name + "'",
                  "the joint's actuator index is not an actuator of the kinematic model");
    }
  }
}

/// The shape of one geometry element: an FCL primitive, or the mesh from the cache.
RobotShape makeShape(const RobotGeometry& geometry, const LinkGeometry& g, const GeometryElement& e,
                     int link_index, internal::MeshCache& meshes) {
  const std::string element = "link '" + g.link + "', <" +
                              (geometry.visual ? "visual" : "collision") + "> number " +
                              std::to_string(e.index + 1);
  RobotShape shape;
  shape.link = link_index;
  shape.element = e.index;
  shape.description = e.shape;
  shape.X_LS = e.X_LS;
  if (!e.X_LS.matrix().allFinite()) {
    throw Error(geometry.source, element, "non-finite geometry origin");
  }
  if (e.shape.type == ShapeType::kMesh) {
    const std::string path = e.shape.mesh_path.empty() ? e.shape.mesh_uri : e.shape.mesh_path;
    shape.geometry = meshes.get(path, e.shape.scale, geometry.source,
                                element + " <mesh filename=\"" + e.shape.mesh_uri + "\">");
  } else {
    shape.geometry = internal::makePrimitive(e.shape, geometry.source, element);
  }
  return shape;
}

}  // namespace

CollisionModel buildCollisionModel(const KinematicModel& kinematics,
                                   const RobotGeometry& geometry) {
  CollisionModel model(kinematics);
  model.source_ = geometry.source;
  model.robot_ = geometry.robot;
  if (geometry.anchor_frame >= static_cast<int>(kinematics.frames().size()) ||
      !geometry.X_WN.matrix().allFinite()) {
    throw Error(geometry.source, "link '" + geometry.anchor_link + "'",
                "the anchor frame is not a frame of the kinematic model");
  }
  if (!geometry.X_WB.matrix().allFinite()) {
    throw Error(geometry.source, "link '" + kinematics.baseFrame() + "'",
                "the base's placement in the world frame is not finite");
  }
  model.anchor_frame_ = std::max(-1, geometry.anchor_frame);
  model.X_WN_ = geometry.X_WN;
  model.X_WB_ = model.anchor_frame_ >= 0 ? Isometry3d::Identity() : geometry.X_WB;
  model.base_is_world_ =
      model.anchor_frame_ < 0 && model.X_WB_.matrix() == Isometry3d::Identity().matrix();
  model.world_link_ = geometry.world_link.empty() ? kinematics.baseFrame() : geometry.world_link;
  model.excluded_links_ = geometry.excluded_links;
  internal::MeshCache meshes;
  std::map<std::string, int> index_of;  // links with geometry
  std::map<std::string, std::string> parent_of;
  for (const LinkGeometry& g : geometry.links) {
    model.urdf_links_.push_back(g.link);
    parent_of[g.link] = g.parent_link;
    checkIndices(kinematics, geometry, g);
    if (g.elements.empty()) continue;
    CollisionLink link;
    link.name = g.link;
    link.frame = g.frame;
    link.branch = g.branch;
    link.X_ML = g.X_ML;
    link.driven_branch = std::any_of(g.branch.begin(), g.branch.end(),
                                     [](const BranchJoint& b) { return b.actuator >= 0; });
    // The nearest ancestor with geometry.
    for (std::string up = g.parent_link; !up.empty(); up = parent_of[up]) {
      const auto found = index_of.find(up);
      if (found != index_of.end()) {
        link.parent = found->second;
        break;
      }
    }
    const int link_index = static_cast<int>(model.links_.size());
    index_of[g.link] = link_index;
    model.links_.push_back(std::move(link));

    for (const GeometryElement& e : g.elements) {
      model.shapes_.push_back(makeShape(geometry, g, e, link_index, meshes));
    }
  }
  std::sort(model.urdf_links_.begin(), model.urdf_links_.end());
  model.num_meshes_ = meshes.size();

  // Constant placements of shapes in their actuator's moving frame.
  for (const RobotShape& shape : model.shapes_) {
    const CollisionLink& link = model.links_[static_cast<size_t>(shape.link)];
    const Frame& frame = modelFrame(kinematics, link.frame);
    model.shape_actuator_.push_back(frame.actuator);
    model.X_MS_.push_back(frame.X_MF * linkInFrame(link, nullptr) * shape.X_LS);
  }

  model.acm_ = adjacentLinksMatrix(model);
  model.updatePairs();
  return model;
}

CollisionModel loadCollisionModel(const std::string& urdf_path, const KinematicModel& kinematics) {
  return loadCollisionModel(urdf_path, kinematics, UrdfGeometryOptions());
}

CollisionModel loadCollisionModel(const std::string& urdf_path, const KinematicModel& kinematics,
                                  const UrdfGeometryOptions& options) {
  return buildCollisionModel(kinematics, loadUrdfGeometry(urdf_path, kinematics, options));
}

namespace {

void checkKinematicData(const CollisionModel& model, const KinematicData& data) {
  if (static_cast<int>(data.X_BM.size()) != model.kinematics().numActuators() ||
      data.theta.size() != model.kinematics().numActuators()) {
    throw std::invalid_argument("the KinematicData does not belong to the model of robot '" +
                                model.robotName() + "'");
  }
}

}  // namespace

Isometry3d worldFromBase(const CollisionModel& model, const KinematicData& kinematic_data) {
  checkKinematicData(model, kinematic_data);
  if (!model.anchored()) return model.X_WB();
  return model.X_WN() *
         framePlacement(model.kinematics(), kinematic_data, model.anchorFrame()).inverse();
}

namespace internal {

Isometry3d linkInBase(const CollisionModel& model, const KinematicData& kinematic_data, int link) {
  const CollisionLink& l = model.links().at(static_cast<size_t>(link));
  const Isometry3d X_BF = framePlacement(model.kinematics(), kinematic_data, l.frame);
  return X_BF * linkInFrame(l, &kinematic_data.theta);
}

}  // namespace internal

Isometry3d linkPlacement(const CollisionModel& model, const KinematicData& kinematic_data,
                         int link) {
  checkKinematicData(model, kinematic_data);
  const Isometry3d X_BL = internal::linkInBase(model, kinematic_data, link);
  return model.baseIsWorld() ? X_BL : worldFromBase(model, kinematic_data) * X_BL;
}

/// W for the motion checks' resolution: the chain's length (from its first joint to its tip)
/// plus the farthest any moving shape reaches from the frame it is carried by (its bounding
/// sphere; the hand and fingers below an arm group's tip, a link's mesh beyond the next joint).
/// A point of a shape on frame j lies at most (the joint-origin distances from joint i to j) +
/// that reach from joint i, and the former sum is at most the chain's length.
double robotReach(const CollisionModel& model) {
  const KinematicModel& km = model.kinematics();
  double beyond = 0.0;
  for (size_t i = 0; i < model.shapes().size(); ++i) {
    const RobotShape& shape = model.shapes()[i];
    const CollisionLink& link = model.link(shape.link);
    const fcl::CollisionGeometryd& g = *shape.geometry;
    double r = g.aabb_radius;
    if (link.driven_branch) {
      // Through the branch joints: each joint origin no farther than its offset.
      double d = km.frames().at(static_cast<size_t>(link.frame)).X_MF.translation().norm();
      for (const BranchJoint& b : link.branch) {
        d += b.X_PJ.translation().norm();
        if (!std::holds_alternative<PrismaticMotion>(b.motion)) continue;
        // Its travel: |m theta + o| with theta = m_a q + o_a over the leading variable's limits
        // (prismatic variables are bounded), or the fixed value of a joint nothing drives.
        if (b.actuator < 0) {
          d += std::abs(b.value);
          continue;
        }
        const Actuator& a = km.actuator(b.actuator);
        const JointLimits& limits = km.variable(a.variable).limits;
        const double q = std::max(std::abs(limits.lower), std::abs(limits.upper));
        d += std::abs(b.multiplier) * (std::abs(a.multiplier) * q + std::abs(a.offset)) +
             std::abs(b.offset);
      }
      d += link.X_ML.translation().norm() + (shape.X_LS * g.aabb_center).norm();
      r += d;
    } else {
      if (model.actuatorOf(static_cast<int>(i)) < 0 && !model.anchored()) continue;  // still
      r += (model.shapeInActuator(static_cast<int>(i)) * g.aabb_center).norm();
    }
    beyond = std::max(beyond, r);
  }
  return km.length() + beyond;
}

Isometry3d shapePlacement(const CollisionModel& model, const KinematicData& kinematic_data,
                          int shape) {
  const RobotShape& s = model.shapes().at(static_cast<size_t>(shape));
  return linkPlacement(model, kinematic_data, s.link) * s.X_LS;
}

}  // namespace cyclik
