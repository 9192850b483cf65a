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
};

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
