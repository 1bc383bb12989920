#include "cyclik/collision/sphere_collision.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cyclik/collision/mesh_loader.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "internal.hpp"
#include "sphere_kernels.hpp"

namespace cyclik {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// kDiscreteFallback: a sub-segment in sphere contact is split until its sphere motion bound
/// is at most this many fallback steps, then checked exactly.
constexpr double kFallbackSplit = 16.0;

enum class Kind { kSphere, kBox, kCylinder, kMesh };

/// A world obstacle as the kernels need it.
struct WorldShape {
  Kind kind = Kind::kSphere;
  double Rt[9] = {};  ///< rotation transposed (row-major)
  double t[3] = {};   ///< centre
  double h[3] = {};   ///< box half sides; cylinder: radius, half length; sphere: radius
  int mesh_root = -1;  ///< mesh: root node in the tree
  Vector3d bound_center = Vector3d::Zero();
  double bound_radius = 0.0;
};

/// A node of a mesh's AABB tree: a leaf holds triangles [first, first + count).
struct Node {
  Vector3d lo, hi;
  int left = -1, right = -1;
  int first = 0, count = 0;
};

struct Triangle {
  Vector3d a, b, c;
};

/// Squared distance of p to the triangle (Ericson, Real-Time Collision Detection, 5.1.5).
double triangleDistance2(const Vector3d& p, const Triangle& t) {
  const Vector3d ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.squaredNorm();
  const Vector3d bp = p - t.b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return (ap - v * ab).squaredNorm();
  }
  const Vector3d cp = p - t.c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return (ap - w * ac).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (p - (t.b + w * (t.c - t.b))).squaredNorm();
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return (ap - ab * v - ac * w).squaredNorm();
}

double boxDistance2(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  const Vector3d e = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return e.squaredNorm();
}

void toArrays(const Isometry3d& X, double* Rt, double* t) {
  const Matrix3d R = X.linear();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Rt[3 * i + j] = R(j, i);
    t[i] = X.translation()[i];
  }
}

}  // namespace

struct SphereData::Impl {
  explicit Impl(const SphereModel& m)
      : model_id(m.id()), kinematics(m.kinematics()), q(m.kinematics().nq()) {
    const auto& y = m.layout();
    const size_t slots = y.x.size();
    x.assign(slots, 0.0);
    yy.assign(slots, 0.0);
    z.assign(slots, 0.0);
    const size_t links = y.link_begin.size();
    X_WC.assign(links, Isometry3d::Identity());
    slot_of = y.slot;
    const size_t tree_nodes = y.node_r.size();
    placed_nodes.assign(tree_nodes, PlacedNode());
    dq_abs = VectorXd::Zero(m.kinematics().nq());
    queue.resize(kQueue);
    stack.reserve(256);
    forwardKinematics(m.kinematics(), kinematics, VectorXd::Zero(m.kinematics().nq()));
  }

  static constexpr size_t kQueue = 1 << 13;

  std::uint64_t model_id;
  KinematicData kinematics;
  VectorXd q;
  // Placed spheres (padded slots, for sphereCenter()).
  std::vector<double> x, yy, z;
  std::vector<Isometry3d> X_WC;  // per link: its carrier frame in W
  double scale = 0.0;            // of the last place(): radii are radius + scale * bound
  const VectorXd* theta = nullptr;  // of the last place(): the actuator values (pair tables)
  // The world.
  std::vector<WorldShape> world;
  std::vector<std::uint8_t> allowed;  // obstacle * links + link
  std::vector<Node> nodes;
  std::vector<Triangle> triangles;
  std::vector<int> stack;
  std::vector<int> slot_of;  // sphere -> slot
  // The tree nodes: world centres placed lazily (node_placed == stamp), motion bounds computed
  // lazily (node_bounded == motion_stamp) from |qb - qa| (dq_abs).
  struct PlacedNode {
    double x = 0.0, y = 0.0, z = 0.0, bound = 0.0;
    std::uint32_t placed = 0, bounded = 0;
  };
  std::vector<PlacedNode> placed_nodes;
  std::uint32_t stamp = 0, motion_stamp = 0;
  VectorXd dq_abs;
  // Motion queue (ring buffer of [t0, t1]).
  std::vector<std::pair<double, double>> queue;
};

struct SphereDataAccess {
  using Impl = SphereData::Impl;
  static SphereData::Impl& impl(SphereData& d) { return *d.impl_; }
  static const SphereData::Impl& impl(const SphereData& d) { return *d.impl_; }
};

namespace {

using Impl = SphereDataAccess::Impl;

void checkData(const SphereModel& model, const Impl& d) {
  if (d.model_id != model.id()) {
    throw std::invalid_argument("the SphereData was made for another SphereModel");
  }
}

int buildTree(Impl& d, std::vector<Triangle>& tris, int first, int count) {
  Node n;
  n.lo = Vector3d::Constant(kInf);
  n.hi = Vector3d::Constant(-kInf);
  for (int i = first; i < first + count; ++i) {
    const Triangle& t = tris[static_cast<size_t>(i)];
    n.lo = n.lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
    n.hi = n.hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
  }
  const int index = static_cast<int>(d.nodes.size());
  d.nodes.push_back(n);
  if (count <= 4) {
    d.nodes[static_cast<size_t>(index)].first = first;
    d.nodes[static_cast<size_t>(index)].count = count;
    return index;
  }
  int axis = 0;
  (n.hi - n.lo).maxCoeff(&axis);
  auto begin = tris.begin() + first;
  auto mid = begin + count / 2;
  std::nth_element(begin, mid, begin + count, [axis](const Triangle& a, const Triangle& b) {
    return a.a[axis] + a.b[axis] + a.c[axis] < b.a[axis] + b.b[axis] + b.c[axis];
  });
  const int left = buildTree(d, tris, first, count / 2);
  const int right = buildTree(d, tris, first + count / 2, count - count / 2);
  d.nodes[static_cast<size_t>(index)].left = left;
  d.nodes[static_cast<size_t>(index)].right = right;
  return index;
}

/// Ball (p, radius) against a mesh tree.
bool ballTouchesMesh(Impl& d, int root, const Vector3d& p, double radius) {
  const double r2 = radius * radius;
  d.stack.clear();
  d.stack.push_back(root);
  while (!d.stack.empty()) {
    const Node& n = d.nodes[static_cast<size_t>(d.stack.back())];
    d.stack.pop_back();
    if (boxDistance2(p, n.lo, n.hi) > r2) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        if (triangleDistance2(p, d.triangles[static_cast<size_t>(i)]) <= r2) return true;
      }
    } else {
      d.stack.push_back(n.left);
      d.stack.push_back(n.right);
    }
  }
  return false;
}

/// Ball (c, radius) against an obstacle: exact for primitives and meshes (touching is contact).
bool ballTouches(Impl& d, const WorldShape& w, const Vector3d& c, double radius) {
  const double reach = radius + w.bound_radius;
  if ((c - w.bound_center).squaredNorm() > reach * reach) return false;
  const double r2 = radius * radius;
  switch (w.kind) {
    case Kind::kSphere:
      return true;
    case Kind::kBox:
    case Kind::kCylinder: {
      const Vector3d p(c.x() - w.t[0], c.y() - w.t[1], c.z() - w.t[2]);
      const Vector3d u(w.Rt[0] * p.x() + w.Rt[1] * p.y() + w.Rt[2] * p.z(),
                       w.Rt[3] * p.x() + w.Rt[4] * p.y() + w.Rt[5] * p.z(),
                       w.Rt[6] * p.x() + w.Rt[7] * p.y() + w.Rt[8] * p.z());
      if (w.kind == Kind::kBox) {
        const Vector3d h(w.h[0], w.h[1], w.h[2]);
        return (u.cwiseAbs() - h).cwiseMax(0.0).squaredNorm() <= r2;
      }
      const double er = std::max(std::hypot(u.x(), u.y()) - w.h[0], 0.0);
      const double ez = std::max(std::abs(u.z()) - w.h[1], 0.0);
      return er * er + ez * ez <= r2;
    }
    case Kind::kMesh:
      return ballTouchesMesh(d, w.mesh_root, c, radius);
  }
  return true;
}

/// The world centre of node n of link l, placed on first use since the last place().
inline Vector3d nodeCenter(const SphereModel::Layout& y, Impl& d, size_t l, int n) {
  const size_t u = static_cast<size_t>(n);
  Impl::PlacedNode& pn = d.placed_nodes[u];
  if (pn.placed != d.stamp) {
    const auto& t = y.tree[u];
    const Vector3d p = d.X_WC[l] * Vector3d(t.x, t.y, t.z);
    pn.x = p.x();
    pn.y = p.y();
    pn.z = p.z();
    pn.placed = d.stamp;
    return p;
  }
  return {pn.x, pn.y, pn.z};
}

/// The effective radius of node n: its radius plus d.scale times its motion bound (computed on
/// first use in a motion).
inline double nodeRadius(const SphereModel::Layout& y, Impl& d, int n) {
  const size_t u = static_cast<size_t>(n);
  if (d.scale == 0.0) return y.tree[u].r;
  Impl::PlacedNode& pn = d.placed_nodes[u];
  if (pn.bounded != d.motion_stamp) {
    const long nq = d.dq_abs.size();
    const double* lever = y.node_lever.data() + u * static_cast<size_t>(nq);
    double b = 0.0;
    for (long i = 0; i < nq; ++i) {
      if (d.dq_abs[i] != 0.0) b += lever[i] * d.dq_abs[i];
    }
    pn.bound = b;
    pn.bounded = d.motion_stamp;
  }
  return y.tree[u].r + d.scale * pn.bound;
}

/// Depth-first traversal bound: deeper than any tree of a cover (a full stack is contact).
constexpr int kStack = 256;

/// Link l's tree against obstacle w: a node whose ball is free clears its leaves.
bool treeTouches(const SphereModel::Layout& y, Impl& d, size_t l, const WorldShape& w) {
  int stack[kStack];
  int top = 0;
  stack[top++] = y.link_root[l];
  while (top > 0) {
    const int n = stack[--top];
    const size_t u = static_cast<size_t>(n);
    if (!ballTouches(d, w, nodeCenter(y, d, l, n), nodeRadius(y, d, n))) continue;
    if (y.tree[u].left < 0 || top + 2 > kStack) return true;
    stack[top++] = y.tree[u].right;
    stack[top++] = y.tree[u].left;
  }
  return false;
}

/// The trees of links a and c against each other (the larger ball of a pair is split).
bool treesTouch(const SphereModel::Layout& y, Impl& d, size_t a, size_t c) {
  std::pair<int, int> stack[kStack];
  int top = 0;
  stack[top++] = {y.link_root[a], y.link_root[c]};
  while (top > 0) {
    const auto [u, v] = stack[--top];
    const double ru = nodeRadius(y, d, u), rv = nodeRadius(y, d, v);
    const double reach = ru + rv;
    if ((nodeCenter(y, d, a, u) - nodeCenter(y, d, c, v)).squaredNorm() > reach * reach) continue;
    const auto& tu = y.tree[static_cast<size_t>(u)];
    const auto& tv = y.tree[static_cast<size_t>(v)];
    const bool leaf_u = tu.left < 0;
    const bool leaf_v = tv.left < 0;
    if ((leaf_u && leaf_v) || top + 2 > kStack) return true;
    if (leaf_v || (!leaf_u && ru >= rv)) {
      stack[top++] = {tu.right, v};
      stack[top++] = {tu.left, v};
    } else {
      stack[top++] = {u, tv.right};
      stack[top++] = {u, tv.left};
    }
  }
  return false;
}

/// Whether the pair's table marks the cell of theta free.
bool tableFree(const SphereModel::Layout::PairTable& table, const VectorXd& theta) {
  int index = 0, stride = 1;
  for (int k = 0; k < table.dims; ++k) {
    const double u = (theta[table.actuator[k]] - table.lo[k]) * table.scale[k];
    if (!(u >= 0.0 && u < table.cells[k])) return false;  // outside the table (or NaN)
    index += stride * static_cast<int>(u);
    stride *= table.cells[k];
  }
  return table.free[static_cast<size_t>(index)] != 0;
}

/// The robot's trees (placed by place(), with the effective radii) against the world and self
/// pairs; a pair whose trees touch is handed to confirm(link, other, world), and the first
/// confirmed one is contact.
template <typename Confirm>
bool spheresHitPairs(const SphereModel& model, Impl& d, const CollisionScope& scope,
                     Confirm&& confirm) {
  const auto& y = model.layout();
  const size_t links = y.link_begin.size();
  if (scope.world && !d.world.empty()) {
    for (size_t l = 0; l < links; ++l) {
      if (y.link_root[l] < 0) continue;
      for (size_t j = 0; j < d.world.size(); ++j) {
        if (d.allowed[j * links + l] != 0) continue;
        if (treeTouches(y, d, l, d.world[j]) &&
            confirm(static_cast<int>(l), static_cast<int>(j), true)) {
          return true;
        }
      }
    }
  }
  if (scope.self) {
    const auto& pairs = model.selfLinkPairs();
    for (size_t k = 0; k < pairs.size(); ++k) {
      const size_t a = static_cast<size_t>(pairs[k].first), c = static_cast<size_t>(pairs[k].second);
      if (y.link_root[a] < 0 || y.link_root[c] < 0) continue;
      const auto& table = y.pair_table[k];
      if (table.dims > 0 && d.scale == 0.0 && tableFree(table, *d.theta)) continue;
      if (treesTouch(y, d, a, c) && confirm(static_cast<int>(a), static_cast<int>(c), false)) {
        return true;
      }
    }
  }
  return false;
}

/// The spheres alone: any touching pair is contact.
bool spheresHit(const SphereModel& model, Impl& d, const CollisionScope& scope) {
  return spheresHitPairs(model, d, scope, [](int, int, bool) { return true; });
}

/// Places link l's spheres (the slots, for sphereCenter()) at d.X_WC[l].
void placeSlots(const SphereModel& model, Impl& d, size_t l) {
  const auto& y = model.layout();
  const int b = y.link_begin[l], e = y.link_end[l];
  const Isometry3d& X = d.X_WC[l];
  double R[9], t[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R[3 * i + j] = X.linear()(i, j);
    t[i] = X.translation()[i];
  }
  const size_t ub = static_cast<size_t>(b);
  internal::placePoints(R, t, y.x.data() + ub, y.y.data() + ub, y.z.data() + ub, d.x.data() + ub,
                        d.yy.data() + ub, d.z.data() + ub, e - b);
}

/// Sets the link poses at kd (the tree nodes are placed lazily), the effective radii radius +
/// scale * bound.
void place(const SphereModel& model, Impl& d, const KinematicData& kd, double scale) {
  kd.made_for.check(model.kinematics(), "KinematicData");
  const auto& y = model.layout();
  const CollisionModel& cm = model.collisionModel();
  const bool placed = !cm.baseIsWorld();
  const Isometry3d X_WB = placed ? worldFromBase(cm, kd) : Isometry3d::Identity();
  const size_t links = y.link_begin.size();
  d.scale = scale;
  d.theta = &kd.theta;
  if (++d.stamp == 0) {  // wrapped: no node is placed
    for (auto& n : d.placed_nodes) n.placed = 0;
    d.stamp = 1;
  }
  for (size_t l = 0; l < links; ++l) {
    if (y.link_begin[l] == y.link_end[l]) continue;
    Isometry3d X_BC;
    if (y.link_driven[l] != 0) {
      X_BC = internal::linkInBase(cm, kd, static_cast<int>(l));
    } else if (y.link_actuator[l] < 0) {
      X_BC = Isometry3d::Identity();
    } else {
      X_BC = kd.X_BM[static_cast<size_t>(y.link_actuator[l])];
    }
    d.X_WC[l] = placed ? X_WB * X_BC : X_BC;
  }
}

}  // namespace

// ----------------------------------------------------------------------------------------------
// SphereData

SphereData::SphereData(const SphereModel& model, const CollisionWorld& world)
    : impl_(std::make_unique<Impl>(model)) {
  setWorld(model, world);
}

SphereData::~SphereData() = default;
SphereData::SphereData(SphereData&&) noexcept = default;
SphereData& SphereData::operator=(SphereData&&) noexcept = default;

void SphereData::setWorld(const SphereModel& model, const CollisionWorld& world) {
  Impl& d = *impl_;
  checkData(model, d);
  std::vector<std::uint8_t> allowed = internal::allowedLinksTable(model.collisionModel(), world);
  d.allowed = std::move(allowed);
  d.world.clear();
  d.nodes.clear();
  d.triangles.clear();
  std::vector<Triangle> tris;
  for (int j = 0; j < world.size(); ++j) {
    const Obstacle& o = world.obstacle(j);
    WorldShape w;
    toArrays(o.X_BO, w.Rt, w.t);
    const Vector3d center = o.X_BO.translation();
    switch (o.shape.type) {
      case ShapeType::kSphere:
        w.kind = Kind::kSphere;
        w.h[0] = o.shape.radius;
        w.bound_center = center;
        w.bound_radius = o.shape.radius;
        break;
      case ShapeType::kBox:
        w.kind = Kind::kBox;
        for (int k = 0; k < 3; ++k) w.h[k] = 0.5 * o.shape.size[k];
        w.bound_center = center;
        w.bound_radius = 0.5 * o.shape.size.norm();
        break;
      case ShapeType::kCylinder:
        w.kind = Kind::kCylinder;
        w.h[0] = o.shape.radius;
        w.h[1] = 0.5 * o.shape.length;
        w.bound_center = center;
        w.bound_radius = std::hypot(o.shape.radius, 0.5 * o.shape.length);
        break;
      case ShapeType::kMesh: {
        w.kind = Kind::kMesh;
        const auto& mesh = static_cast<const MeshGeometry&>(*world.geometry(j));
        tris.clear();
        for (int t = 0; t < mesh.num_tris; ++t) {
          const auto& f = mesh.tri_indices[t];
          tris.push_back(Triangle{o.X_BO * mesh.vertices[f[0]], o.X_BO * mesh.vertices[f[1]],
                                  o.X_BO * mesh.vertices[f[2]]});
        }
        const int first = static_cast<int>(d.triangles.size());
        // Build on a temporary list, then append in the tree's order.
        std::vector<Triangle> all = d.triangles;
        all.insert(all.end(), tris.begin(), tris.end());
        w.mesh_root = buildTree(d, all, first, static_cast<int>(tris.size()));
        d.triangles = std::move(all);
        const Node& root = d.nodes[static_cast<size_t>(w.mesh_root)];
        w.bound_center = 0.5 * (root.lo + root.hi);
        w.bound_radius = 0.5 * (root.hi - root.lo).norm();
        break;
      }
    }
    d.world.push_back(w);
  }
}

int SphereData::numObstacles() const { return static_cast<int>(impl_->world.size()); }

KinematicData& SphereData::kinematics() { return impl_->kinematics; }

Vector3d SphereData::sphereCenter(int sphere) const {
  const size_t u = static_cast<size_t>(impl_->slot_of.at(static_cast<size_t>(sphere)));
  return {impl_->x[u], impl_->yy[u], impl_->z[u]};
}

// ----------------------------------------------------------------------------------------------
// Queries

void placeSpheres(const SphereModel& model, SphereData& data, const KinematicData& kinematic_data) {
  Impl& d = SphereDataAccess::impl(data);
  checkData(model, d);
  place(model, d, kinematic_data, 0.0);
  for (size_t l = 0; l < d.X_WC.size(); ++l) {
    if (model.layout().link_begin[l] != model.layout().link_end[l]) placeSlots(model, d, l);
  }
}

bool spheresInCollision(const SphereModel& model, SphereData& data,
                        const KinematicData& kinematic_data, const CollisionScope& scope) {
  Impl& d = SphereDataAccess::impl(data);
  checkData(model, d);
  place(model, d, kinematic_data, 0.0);
  return spheresHit(model, d, scope);
}

bool spheresInCollision(const SphereModel& model, SphereData& data,
                        const Eigen::Ref<const VectorXd>& q, const CollisionScope& scope) {
  Impl& d = SphereDataAccess::impl(data);
  checkData(model, d);
  if (q.size() != model.kinematics().nq()) {
    throw std::invalid_argument("spheresInCollision: q has " + std::to_string(q.size()) +
                                " values, the model " + std::to_string(model.kinematics().nq()));
  }
  forwardKinematics(model.kinematics(), d.kinematics, q);
  place(model, d, d.kinematics, 0.0);
  return spheresHit(model, d, scope);
}

bool isInCollisionTiered(const SphereModel& model, SphereData& data,
                         const CollisionModel& exact_model, CollisionData& exact_data,
                         const KinematicData& kinematic_data, const CollisionScope& scope,
                         TieredMode mode) {
  if (mode == TieredMode::kSpheresOnly) {
    return spheresInCollision(model, data, kinematic_data, scope);
  }
  // Each pair the spheres flag goes to FCL alone (its shapes against the obstacle or the other
  // link's shapes): every pair FCL finds in contact is flagged, so the answer is FCL's.
  Impl& d = SphereDataAccess::impl(data);
  checkData(model, d);
  place(model, d, kinematic_data, 0.0);
  bool placed = false;
  return spheresHitPairs(model, d, scope, [&](int link, int other, bool world) {
    if (!placed) {
      updatePlacements(exact_model, exact_data, kinematic_data);
      placed = true;
    }
    return internal::linkPairInCollision(exact_model, exact_data, link, other, world);
  });
}

SphereMotionResult certifyMotion(const SphereModel& model, SphereData& data,
                                 const Eigen::Ref<const VectorXd>& qa,
                                 const Eigen::Ref<const VectorXd>& qb,
                                 const SphereMotionOptions& options,
                                 const CollisionModel* exact_model, CollisionData* exact_data) {
  Impl& d = SphereDataAccess::impl(data);
  checkData(model, d);
  const KinematicModel& km = model.kinematics();
  const int nq = km.nq();
  if (qa.size() != nq || qb.size() != nq) {
    throw std::invalid_argument("certifyMotion: qa and qb need " + std::to_string(nq) +
                                " values, not " + std::to_string(qa.size()) + " and " +
                                std::to_string(qb.size()));
  }
  const bool fallback = options.mode == MotionCertification::kDiscreteFallback;
  if (fallback && (exact_model == nullptr || exact_data == nullptr)) {
    throw std::invalid_argument(
        "certifyMotion: MotionCertification::kDiscreteFallback needs exact_model and exact_data");
  }
  if (!(options.initial_step >= 0.0)) {
    throw std::invalid_argument("certifyMotion: SphereMotionOptions::initial_step must not be "
                                "negative, not " + std::to_string(options.initial_step));
  }
  SphereMotionResult result;
  // The motion's |dq| (node bounds follow lazily from it) and the largest bound of any sphere
  // (a root's bound holds for all its leaves).
  const auto& y = model.layout();
  d.dq_abs = (qb - qa).cwiseAbs();
  if (++d.motion_stamp == 0) {
    for (auto& n : d.placed_nodes) n.bounded = 0;
    d.motion_stamp = 1;
  }
  double max_bound = 0.0;
  d.scale = 1.0;
  for (size_t l = 0; l < y.link_root.size(); ++l) {
    if (y.link_root[l] < 0) continue;
    const int root = y.link_root[l];
    max_bound = std::max(max_bound, nodeRadius(y, d, root) - y.tree[static_cast<size_t>(root)].r);
  }
  auto stateAt = [&](double t) {
    for (int k = 0; k < nq; ++k) d.q[k] = qa[k] + t * (qb[k] - qa[k]);
    forwardKinematics(km, d.kinematics, d.q);
  };
  // Exact discrete check of [t0, t1]; true if free.
  auto exactSegment = [&](double t0, double t1) {
    ++result.fallbacks;
    const double length = max_bound * (t1 - t0);
    const int steps = std::max(1, static_cast<int>(std::ceil(length / options.fallback_step)));
    for (int i = 0; i <= steps; ++i) {
      stateAt(t0 + (t1 - t0) * i / steps);
      ++result.exact_states;
      if (isInCollision(*exact_model, *exact_data, d.kinematics, options.scope)) return false;
    }
    return true;
  };
  const size_t cap = d.queue.size();
  size_t head = 0, tail = 0, count = 0;
  // The rake: the motion cut first into segments along which no sphere moves more than
  // initial_step (inflations that could pass), in an order spread over the motion (bit
  // reversal), then bisected breadth first.
  int segments = 1;
  if (options.initial_step > 0.0 && max_bound > options.initial_step) {
    segments = static_cast<int>(std::min<double>(std::ceil(max_bound / options.initial_step),
                                                 static_cast<double>(cap / 4)));
  }
  int bits = 0;
  while ((1 << bits) < segments) ++bits;
  for (int k = 0; k < (1 << bits); ++k) {
    int r = 0;
    for (int b = 0; b < bits; ++b) r |= ((k >> b) & 1) << (bits - 1 - b);
    if (r >= segments) continue;
    d.queue[tail] = {static_cast<double>(r) / segments, static_cast<double>(r + 1) / segments};
    tail = (tail + 1) % cap;
    ++count;
  }
  while (count > 0) {
    const auto [t0, t1] = d.queue[head];
    head = (head + 1) % cap;
    --count;
    const double m = 0.5 * (t0 + t1);
    const double half = 0.5 * (t1 - t0);
    stateAt(m);
    ++result.states;
    place(model, d, d.kinematics, half);
    if (!spheresHit(model, d, options.scope)) continue;  // certified
    // Contact of the inflated spheres: is the state itself in contact? The same state, so the
    // link poses and the nodes placed so far stay; only the inflation goes.
    ++result.states;
    d.scale = 0.0;
    const bool contact = spheresHit(model, d, options.scope);
    const bool too_small = max_bound * half < options.min_split || count + 2 > cap;
    if (!fallback) {
      if (contact || too_small) return result;
    } else if (contact || too_small) {
      if (contact) {
        ++result.exact_states;
        if (isInCollision(*exact_model, *exact_data, d.kinematics, options.scope)) return result;
      }
      // Short enough (or not splittable): exact states along it; else split further so the
      // parts away from the contact can still be certified.
      if (too_small || max_bound * (t1 - t0) <= kFallbackSplit * options.fallback_step) {
        if (!exactSegment(t0, t1)) return result;
        continue;
      }
    }
    d.queue[tail] = {t0, m};
    tail = (tail + 1) % cap;
    d.queue[tail] = {m, t1};
    tail = (tail + 1) % cap;
    count += 2;
  }
  result.free = true;
  return result;
}


// ----------------------------------------------------------------------------------------------
// The self pairs' tables (SphereCoverOptions::self_pair_cells)

void SphereModel::buildPairTables() {
  Layout& y = layout_;
  const auto& pairs = self_link_pairs_;
  y.pair_table.assign(pairs.size(), Layout::PairTable());
  const int cells = options_.self_pair_cells;
  const KinematicModel& km = collision_.kinematics();
  if (cells == 0 || collision_.anchored() || pairs.empty()) return;
  SphereData data(*this);
  Impl& d = SphereDataAccess::impl(data);
  KinematicData kd(km);
  const int nq = km.nq();
  // Every variable at the middle of its limits (0 where they are not finite).
  VectorXd q0(nq);
  for (int i = 0; i < nq; ++i) {
    const JointLimits& lim = km.variable(i).limits;
    q0[i] = std::isfinite(lim.lower) && std::isfinite(lim.upper) ? 0.5 * (lim.lower + lim.upper) : 0.0;
  }
  std::vector<int> drives(static_cast<size_t>(nq), 0);
  for (int j = 0; j < km.numActuators(); ++j) ++drives[static_cast<size_t>(km.actuator(j).variable)];
  for (size_t k = 0; k < pairs.size(); ++k) {
    size_t lower = static_cast<size_t>(pairs[k].first), upper = static_cast<size_t>(pairs[k].second);
    if (y.link_root[lower] < 0 || y.link_root[upper] < 0) continue;
    if (y.link_driven[lower] != 0 || y.link_driven[upper] != 0) continue;
    if (y.link_actuator[lower] > y.link_actuator[upper]) std::swap(lower, upper);
    const int ia = y.link_actuator[lower], ic = y.link_actuator[upper];
    const int dims = ic - ia;
    if (dims < 1 || dims > 2) continue;
    Layout::PairTable table;
    table.dims = dims;
    bool ok = true;
    for (int t = 0; t < dims && ok; ++t) {
      const Actuator& a = km.actuator(ia + 1 + t);
      const JointLimits& lim = km.variable(a.variable).limits;
      ok = drives[static_cast<size_t>(a.variable)] == 1 && a.multiplier != 0.0 &&
           std::isfinite(lim.lower) && std::isfinite(lim.upper) && lim.upper > lim.lower &&
           (std::holds_alternative<RevoluteMotion>(a.motion) ||
            std::holds_alternative<PrismaticMotion>(a.motion));
      if (!ok) break;
      const double t0 = a.multiplier * lim.lower + a.offset, t1 = a.multiplier * lim.upper + a.offset;
      table.actuator[t] = ia + 1 + t;
      table.lo[t] = std::min(t0, t1);
      table.cells[t] = cells;
      table.scale[t] = cells / std::abs(t1 - t0);
    }
    if (!ok) continue;
    table.free.assign(static_cast<size_t>(table.cells[0]) * static_cast<size_t>(table.cells[1]), 0);
    VectorXd q = q0;
    for (int i1 = 0; i1 < table.cells[1]; ++i1) {
      for (int i0 = 0; i0 < table.cells[0]; ++i0) {
        // The cell's centre; its half widths as the motion the upper link's radii grow by.
        d.dq_abs.setZero();
        const int index[2] = {i0, i1};
        for (int t = 0; t < dims; ++t) {
          const Actuator& a = km.actuator(table.actuator[t]);
          const double theta = table.lo[t] + (index[t] + 0.5) / table.scale[t];
          q[a.variable] = (theta - a.offset) / a.multiplier;
          d.dq_abs[a.variable] = 0.5 / table.scale[t] / std::abs(a.multiplier);
        }
        forwardKinematics(km, kd, q);
        place(*this, d, kd, 1.0);
        if (++d.motion_stamp == 0) {
          for (auto& n : d.placed_nodes) n.bounded = 0;
          d.motion_stamp = 1;
        }
        if (!treesTouch(y, d, lower, upper)) {
          table.free[static_cast<size_t>(i0 + table.cells[0] * i1)] = 1;
        }
      }
    }
    y.pair_table[k] = std::move(table);
  }
}

}  // namespace cyclik
