// SPDX-License-Identifier: BSD-3-Clause
// Textbook grasps on the unit sphere (centre 0, rho = 1), shared by the grasp tests.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "core/random.h"
#include "grasp/wrench.h"

namespace dexplan::grasp_cases {

/// Contact at unit-sphere point p with the inward normal -p.
inline PointContact SphereContact(const Eigen::Vector3d& p) {
  PointContact c;
  c.p_OC = p.normalized();
  c.n_O = -c.p_OC;
  return c;
}

/// Three contacts 120 degrees apart on the equator.
inline std::vector<PointContact> ThreeOnEquator() {
  std::vector<PointContact> out;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 3.0;
    out.push_back(SphereContact({std::cos(a), std::sin(a), 0.0}));
  }
  return out;
}

/// Two antipodal contacts on the x axis.
inline std::vector<PointContact> Antipodal() {
  return {SphereContact({1, 0, 0}), SphereContact({-1, 0, 0})};
}

/// The vertices of a regular tetrahedron inscribed in the unit sphere.
inline std::vector<PointContact> Tetrahedron() {
  return {SphereContact({1, 1, 1}), SphereContact({1, -1, -1}), SphereContact({-1, 1, -1}),
          SphereContact({-1, -1, 1})};
}

inline WrenchScale UnitScale() { return WrenchScale{}; }

// Point contact with friction, `edges` cone edges.
inline ContactModelOptions PointModel(double mu, int edges = 8) {
  ContactModelOptions model;
  model.mu = mu;
  model.cone_edges = edges;
  return model;
}

// Soft finger with torsional friction coefficient gamma.
inline ContactModelOptions SoftModel(double mu, double gamma) {
  ContactModelOptions model = PointModel(mu);
  model.type = ContactType::kSoftFinger;
  model.torsional_friction = gamma;
  return model;
}

/// k random contacts on the unit sphere; each inward normal is tilted from -p by up to
/// `max_tilt` (rad) so that grasps range from clearly force closure to clearly not.
inline std::vector<PointContact> RandomSphereGrasp(RandomGenerator* rng, int k, double max_tilt) {
  std::vector<PointContact> out;
  for (int i = 0; i < k; ++i) {
    PointContact c = SphereContact(rng->UnitVector());
    const Eigen::Vector3d axis = c.n_O.cross(rng->UnitVector()).normalized();
    const double tilt = rng->Uniform(0.0, max_tilt);
    c.n_O = (std::cos(tilt) * c.n_O + std::sin(tilt) * axis).normalized();
    out.push_back(c);
  }
  return out;
}

}  // namespace dexplan::grasp_cases
