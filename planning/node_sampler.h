// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <optional>

#include "core/problem.h"
#include "core/random.h"
#include "planning/configuration.h"
#include "planning/validity.h"
#include "solvers/gs_projection.h"

namespace dexplan {

/// Where GsNodeSampler draws its guesses.
struct NodeSamplerOptions {
  /// Object positions are drawn uniformly in the box spanned by the start and goal
  /// positions, grown by this margin (m, >= 0) on every side; orientations uniformly.
  double position_margin = 0.02;
  /// Contact directions, and the outward surface normals there, are drawn within this angle
  /// (rad, > 0) of the horizontal direction from the object to each finger's base (the side
  /// each finger can reach and approach from outside).
  double contact_cone_angle = 1.0471975511965976;  // 60 degrees
  /// The fraction of samples (in [0, 1]) whose orientation is drawn from the informed set
  /// instead of uniformly: the orientations R with angle(R_start, R) + angle(R, R_goal) <=
  /// angle(R_start, R_goal) + informed_slack, those a rotation from start to goal through R
  /// turns at most informed_slack (rad, > 0) more than it must (InformedRotation()). As
  /// informed RRT* samples its ellipsoid: a node far off the start-goal rotation gives a
  /// path that turns the object back and forth, and more regrasps.
  double informed_fraction = 0.5;
  double informed_slack = 0.5;
};

/// Tries of InformedRotation().
inline constexpr int kInformedRotationTries = 1000;

/// A uniform random rotation R with angle(R_start, R) + angle(R, R_goal) <= angle(R_start,
/// R_goal) + `slack` (rad), by rejection from uniform rotations within that bound of
/// R_start: the first of kInformedRotationTries draws inside the set, else the last draw.
Eigen::Matrix3d InformedRotation(const Eigen::Matrix3d& R_start, const Eigen::Matrix3d& R_goal,
                                 double slack, RandomGenerator* rng);

/// Samples configurations of GS_n for Algorithm 1's explore() (seed paper §II.B.1): a
/// random object pose and one random surface contact per finger (radial ray casts on a
/// star-shaped object, uniform surface samples otherwise), projected onto GS_n by
/// GsProjector (Ipopt), then checked by the ValidityChecker (reach, force closure, approach,
/// collision). Not thread-safe (the projector and checker are not).
class GsNodeSampler {
 public:
  /// `problem`, `projector` and `checker` must outlive the sampler and belong to the same
  /// hand and object.
  GsNodeSampler(const Problem& problem, const NodeSamplerOptions& options,
                GsProjector* projector, ValidityChecker* checker);

  /// One sample: a valid configuration of GS_n (joints by IK, every finger grasping), or
  /// nullopt if no contact guess was found in the cone, the projection failed or the
  /// projected configuration is not valid. Draws from `rng` only.
  std::optional<ManipulationConfiguration> Sample(RandomGenerator* rng);

 private:
  const Problem& problem_;
  NodeSamplerOptions options_;
  GsProjector* projector_;
  ValidityChecker* checker_;
};

}  // namespace dexplan
