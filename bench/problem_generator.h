// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "core/hand_model.h"
#include "core/object_model.h"
#include "core/random.h"
#include "planning/configuration.h"

namespace dexplan {

/// Families of random objects for the planner soak (`dexplan generate`, scripts/soak.sh).
enum class ObjectClass {
  kHull,       ///< convex hull of random points in an ellipsoid (star-shaped)
  kExtrusion,  ///< extruded random polygon (star-shaped polygon, concave corners possible)
  kBoxUnion,   ///< union of two or three boxes of one height: an L, T or U block
  kTorus,      ///< torus (never star-shaped about its centroid)
};

/// Stable name of a class: `hull`, `extrusion`, `boxes`, `torus`.
std::string_view ToString(ObjectClass object_class);
/// The class named `name` (as ToString writes it), or nullopt.
std::optional<ObjectClass> ParseObjectClass(std::string_view name);

/// A random closed mesh of class `object_class`: its largest bounding-box extent is drawn
/// uniformly in [0.03, 0.12] m, its triangle count log-uniformly in [12, 10000] (reached by
/// the shape's own resolution and by midpoint subdivision, which keeps the shape), centred
/// at its bounding-box centre. Draws from `rng` only.
TriangleMesh MakeRandomObject(ObjectClass object_class, RandomGenerator* rng);

/// Splits every triangle into four at its edge midpoints (shared midpoints), a closed
/// mesh stays closed and consistently oriented; the shape does not change.
TriangleMesh SubdivideMidpoints(const TriangleMesh& mesh);

/// Options of GenerateProblem.
struct ProblemGeneratorOptions {
  std::uint64_t seed = 0;
  ObjectClass object_class = ObjectClass::kHull;
  /// Nominal object position in the world (m): the seed problems' start position, 8.5 cm
  /// above the palm centre, where the four fingers' workspaces overlap.
  Eigen::Vector3d nominal_position{0.0, 0.0, 0.085};
  /// The start position is drawn uniformly within this offset (m) of the nominal one.
  double max_offset = 0.005;
  /// Candidate configurations (pose and contacts) tried for the start and for the goal
  /// before giving up (> 0).
  int max_attempts = 3000;
  /// Random contacts per finger are drawn within this angle (rad) of the horizontal
  /// direction from the object to the finger's base, on surface facing that direction.
  double contact_cone_angle = 1.0471975511965976;  // 60 degrees
  /// The object: this closed mesh (m, object frame) instead of a random one of
  /// `object_class`, named `name` (then required: letters, digits, `_`, `-`, `.`).
  std::optional<TriangleMesh> mesh;
  std::string name;
  /// The start orientation of the object frame in the world; nullopt: uniformly random.
  std::optional<Eigen::Matrix3d> start_rotation;
  /// The goal's turn about the object's reference point (axis in the world frame);
  /// nullopt: random (see GenerateProblem).
  std::optional<Eigen::AngleAxisd> turn;
};

/// A generated query: the object mesh and start and goal configurations of GS_n whose
/// joints were filled by the validity check they passed.
struct GeneratedProblem {
  std::string name;  ///< `soak_<class>_<seed>`, or the options' name for a given mesh
  ObjectClass object_class = ObjectClass::kHull;
  bool given_mesh = false;  ///< the mesh came from ProblemGeneratorOptions::mesh
  std::uint64_t seed = 0;
  TriangleMesh mesh;
  ManipulationConfiguration start;
  ManipulationConfiguration goal;
  /// The goal's rotation relative to the start, about the object's reference point (rad).
  double turn_angle = 0.0;
  Eigen::Vector3d turn_axis = Eigen::Vector3d::UnitZ();
  int start_attempts = 0;  ///< candidates tried for the start
  int goal_attempts = 0;   ///< candidates tried for the goal
};

/// Generates a random problem for `hand`: a random object of the options' class (or the
/// options' mesh), a random start pose near the nominal position (uniform orientation unless
/// `start_rotation` is given), and a goal pose turned by an angle uniform in [pi/6, pi] about
/// a random axis (the vertical half of the time), or by the options' `turn`. Each
/// grasp uses every finger: one random surface contact per finger in its cone, accepted when
/// ValidityChecker::Check passes (reach within the joint limits, approach, force closure,
/// collision) and some finger can let go (CheckReleasable). Deterministic in `options.seed`.
/// @throws std::runtime_error naming the seed and class (or mesh name) if no valid start or
///         goal was found within `options.max_attempts` candidates each.
/// @throws InputError if `options` are out of range: attempts < 1, a negative offset, a given
///         mesh without triangles or a valid name, a start rotation that is not one, a turn
///         whose axis is not a finite non-zero vector or whose angle is not finite.
GeneratedProblem GenerateProblem(const HandModel& hand, const ProblemGeneratorOptions& options);

/// Writes `problem` into `dir` (created if missing) as `<name>.off` (the mesh, 17 significant
/// digits) and `<name>.yaml` (docs/problem-format.md; contacts as object-frame points, poses
/// as xyz + quat; `hand_file` referenced relative to `dir`). Returns the YAML path.
/// @throws InputError if a file cannot be written.
std::filesystem::path WriteGeneratedProblem(const GeneratedProblem& problem,
                                            const HandModel& hand,
                                            const std::filesystem::path& hand_file,
                                            const std::filesystem::path& dir);

}  // namespace dexplan
