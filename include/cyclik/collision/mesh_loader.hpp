#pragma once

/// Triangle meshes read with assimp into FCL bounding-volume hierarchies.

#include <memory>
#include <string>

#include "cyclik/collision/fcl_fwd.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik {

/// The FCL geometry of a mesh: a BVH of oriented boxes and rectangle swept spheres (OBBRSS),
/// the bounding volume FCL 0.7 handles without copying the model for collision (OBB) and
/// distance (RSS) alike.
using MeshGeometry = fcl::BVHModel<fcl::OBBRSSd>;

/// Loads a triangle mesh file (STL ASCII or binary, Collada DAE or Wavefront OBJ, told by the
/// file's extension in any letter case and checked against its content) with every vertex
/// multiplied per axis by `scale` (a negative factor mirrors the mesh, as humanoids' left and
/// right parts do in URDF: the triangles' winding is then reversed), and builds its hierarchy (its local AABB computed too, so
/// CollisionObjects need not touch it again).
///
/// Only these three formats are read, each by assimp 5.2's reader of that format alone, from
/// the file's bytes (no other file is opened: an OBJ's material library is not needed). What
/// assimp would trust unchecked is checked first: an STL must be complete (binary: the
/// 84 + 50 n bytes its header announces, whatever the header's text; ASCII: facets of three
/// vertices and `endsolid`), a COLLADA file must nest at most 128 elements deep, its
/// `<instance_node>` references must be free of cycles and expand to at most 100000 nodes, its
/// accessors must stay inside their arrays, and its `<p>` index lists must hold integers alone,
/// as many lists as their primitives' count says.
///
/// Every node of the file's scene graph is applied, the root node included. Collada files keep
/// their own axes (the `<up_axis>` rotation is not applied, as ROS tools do: URDF meshes are
/// drawn in the link frame as written) and their `<unit meter>` is honoured (RViz's result).
/// Points and lines are dropped; polygons are triangulated.
///
/// @throws cyclik::Error(path, ...) for a missing, empty, unreadable, truncated or corrupt file,
/// another format (named, with what the file holds), a file without triangles, non-finite
/// vertices, or a scale factor that is zero or not finite.
std::shared_ptr<MeshGeometry> loadMesh(const std::string& path,
                                       const Vector3d& scale = Vector3d::Ones());

}  // namespace cyclik
