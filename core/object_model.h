// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/random.h"
#include "core/triangle_bvh.h"

namespace dexplan {

class ConfigNode;

/// A triangle mesh: vertices (m) and triangles as vertex index triples.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

/// A point on the object surface, in the object frame O.
struct SurfacePoint {
  Eigen::Vector3d p_OS = Eigen::Vector3d::Zero();  ///< the point (m)
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();  ///< outward unit normal of its face
  int face = -1;                                    ///< triangle index
};

/// Result of a closest-point query.
struct ClosestPoint {
  SurfacePoint point;
  double distance = 0.0;  ///< |query - point| (m), >= 0
};

/// A crossing of a line with an object's surface.
struct MeshLineCrossing {
  double t = 0.0;  ///< line parameter, in units of the direction's length
  int face = -1;   ///< triangle index
};

/// An immutable rigid object: a closed, consistently oriented triangle mesh with outward
/// face normals, expressed in the object frame O.
///
/// The constructor checks the mesh and derives everything a query needs: face normals and
/// areas, the area table for sampling, the reference point `c` (the volume centroid unless
/// given), the torque scale `rho` (largest vertex distance from `c`, GraspIt!'s convention,
/// unless given), whether the mesh is star-shaped about `c`, and a bounding-box tree over
/// the faces for the closest-point and ray queries.
class ObjectModel {
 public:
  ObjectModel() = default;
  /// Throws InputError naming `source` if the mesh is empty, has out-of-range or repeated
  /// indices, degenerate (zero-area) triangles, non-finite vertices, is open or non-manifold
  /// (every edge must be shared by exactly two triangles), inconsistently oriented, or if
  /// `rho` is given and not positive. A mesh wound inward (negative volume) is flipped.
  ObjectModel(std::string name, TriangleMesh mesh, const std::string& source = "object",
              std::optional<Eigen::Vector3d> reference_point = std::nullopt,
              std::optional<double> rho = std::nullopt);

  const std::string& name() const { return name_; }
  const TriangleMesh& mesh() const { return mesh_; }
  int num_vertices() const { return static_cast<int>(mesh_.vertices.size()); }
  int num_triangles() const { return static_cast<int>(mesh_.triangles.size()); }
  const Eigen::Vector3d& face_normal(int face) const { return normals_[face]; }
  double face_area(int face) const { return areas_[face]; }
  double surface_area() const { return total_area_; }
  /// Enclosed volume (m^3), > 0.
  double volume() const { return volume_; }
  /// Reference point c in O: torques and radial parameterisation are about it.
  const Eigen::Vector3d& reference_point() const { return reference_point_; }
  /// Torque scale rho (m).
  double rho() const { return rho_; }
  /// Axis-aligned bounding box in O.
  const Eigen::Vector3d& bbox_min() const { return bbox_min_; }
  const Eigen::Vector3d& bbox_max() const { return bbox_max_; }
  /// True if every face plane has c strictly on its inner side (margin > 1e-9 relative to
  /// the object's size): then every ray from c meets the surface exactly once.
  bool is_star_shaped() const { return star_shaped_; }
  /// Smallest distance from c to a face plane (m); positive iff star-shaped.
  double star_margin() const { return star_margin_; }

  /// Area-weighted uniform sample of the surface.
  SurfacePoint SampleSurface(RandomGenerator* rng) const;
  /// Closest point of the surface to p_OQ: exact, the same as a loop over all triangles
  /// (the lowest face index among equally close ones).
  ClosestPoint FindClosestPoint(const Eigen::Vector3d& p_OQ) const;
  /// The surface point where the ray from c in direction `u_O` (any nonzero length) leaves
  /// the mesh; nullopt if u is zero or no face is hit. For star-shaped objects it exists and
  /// is unique. For other objects the ray may cross the surface several times; the result
  /// is the farthest crossing, where the ray finally leaves the mesh. Rays through shared
  /// edges and vertices hit (a small barycentric tolerance absorbs rounding).
  std::optional<SurfacePoint> RadialRayCast(const Eigen::Vector3d& u_O) const;
  /// Among the faces the line origin_O + t·direction_O (t ∈ R) crosses, by
  /// IntersectLineTriangle with `barycentric_tolerance`, the crossing with the smallest |t|,
  /// the lowest face index among equal ones; nullopt if it crosses none.
  /// @pre barycentric_tolerance >= 0.
  std::optional<MeshLineCrossing> NearestLineCrossing(const Eigen::Vector3d& origin_O,
                                                      const Eigen::Vector3d& direction_O,
                                                      double barycentric_tolerance) const;
  /// Generalised winding number of the surface about p_OQ: the sum of the solid angles of
  /// the triangles seen from p_OQ over 4 pi (Van Oosterom and Strackee's formula). The mesh
  /// is closed and wound outward, so it is 1 inside and 0 outside, up to rounding, for any
  /// shape. On the surface itself it is undefined: either value, or one between, may come
  /// out. Exact, over all triangles.
  double WindingNumber(const Eigen::Vector3d& p_OQ) const;
  /// True if p_OQ is inside the object: its winding number is above 1/2.
  bool Contains(const Eigen::Vector3d& p_OQ) const { return WindingNumber(p_OQ) > 0.5; }

 private:
  std::string name_;
  TriangleMesh mesh_;
  std::vector<Eigen::Vector3d> normals_;
  std::vector<double> areas_;
  std::vector<double> cumulative_area_;
  double total_area_ = 0.0;
  double volume_ = 0.0;
  Eigen::Vector3d reference_point_ = Eigen::Vector3d::Zero();
  double rho_ = 0.0;
  Eigen::Vector3d bbox_min_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max_ = Eigen::Vector3d::Zero();
  bool star_shaped_ = false;
  double star_margin_ = 0.0;
  internal::TriangleBvh bvh_;
};

/// Icosphere of the given radius (m): an icosahedron subdivided `subdivisions` times
/// (20 * 4^s triangles), vertices projected onto the sphere. Centred at the origin.
TriangleMesh MakeIcosphere(double radius, int subdivisions);

/// `mesh` with every triangle split into four at its edge midpoints, `levels` times
/// (4^levels times as many triangles, on the same surface: the midpoints are not moved).
/// Throws InputError if `levels` is not in [0, 7].
TriangleMesh SubdivideMesh(TriangleMesh mesh, int levels);

/// Axis-aligned box with full edge lengths `size` (m), centred at the origin, 12 triangles.
TriangleMesh MakeBox(const Eigen::Vector3d& size);

/// Pencil: a hexagonal prism along the object z axis, `length` (m) from end to end,
/// `width` (m) across flats, centred at the origin. With `tip_length` > 0 the +z end is
/// sharpened into a hexagonal pyramid of that height (included in `length`).
TriangleMesh MakePencil(double length, double width, double tip_length);

/// Cylinder along the z axis, centred at the origin: `radius` and `height` (m), `segments`
/// (>= 3) around the axis, the side in bands about as tall as a segment is wide, each cap a
/// fan about its centre (a can). Throws InputError for a radius or height that is not
/// positive, or fewer than 3 segments.
TriangleMesh MakeCylinder(double radius, double height, int segments);

/// Torus about the z axis, centred at the origin: tube centre radius `major` (m), tube radius
/// `minor` (m), `n_major` segments around z and `n_minor` around the tube (2 n_major n_minor
/// triangles, wound outward). Throws InputError unless major > minor > 0 and both counts are
/// at least 3.
TriangleMesh MakeTorus(double major, double minor, int n_major, int n_minor);

/// Reads a triangle mesh file (STL, OBJ, or any format assimp reads), joining identical
/// vertices and scaling by `scale`. Throws InputError naming the file if it cannot be read
/// or holds no triangles.
TriangleMesh LoadMeshFile(const std::filesystem::path& file, double scale = 1.0);

/// Builds an object from a YAML `object:` map (docs/object-format.md): `shape` sphere, box,
/// pencil or mesh with its size keys, optional `name`, `reference_point` and `rho`. Throws
/// InputError naming the file, line and key of any bad or unknown entry.
ObjectModel LoadObject(const ConfigNode& node);

namespace internal {

/// Reference implementations of ObjectModel's mesh queries by loops over all faces in index
/// order (no tree), for tests and benchmarks: ObjectModel's answers must equal them bit for
/// bit.
ClosestPoint FindClosestPointBruteForce(const ObjectModel& object, const Eigen::Vector3d& p_OQ);
/// See FindClosestPointBruteForce.
std::optional<SurfacePoint> RadialRayCastBruteForce(const ObjectModel& object,
                                                    const Eigen::Vector3d& u_O);
/// See FindClosestPointBruteForce.
std::optional<MeshLineCrossing> NearestLineCrossingBruteForce(
    const ObjectModel& object, const Eigen::Vector3d& origin_O,
    const Eigen::Vector3d& direction_O, double barycentric_tolerance);

}  // namespace internal

}  // namespace dexplan
