// SPDX-License-Identifier: BSD-3-Clause
#include "planning/problem_checks.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/errors.h"
#include "grasp/force_closure.h"
#include "grasp/wrench.h"

namespace dexplan {

std::string ReleaseReport::Describe(const HandModel& hand) const {
  if (fingers.empty()) {
    return fmt::format("no finger can let go: no {} of the {} contacts are force closure",
                       std::max(num_contacts - 1, 0), num_contacts);
  }
  std::string names;
  std::string margins;
  for (int f : fingers) {
    names += (names.empty() ? "" : ", ") + hand.finger(f).name;
    margins += fmt::format("{}{:.3g}", margins.empty() ? "" : ", ", d_star[f]);
  }
  return fmt::format("{} can let go (d* without {}: {})", names,
                     fingers.size() == 1 ? "it" : "each", margins);
}

ReleaseReport CheckReleasable(const ObjectModel& object, const ManipulationConfiguration& config,
                              const ValidityOptions& options) {
  options.Validate("validity");
  const std::vector<int> grasping = config.GraspingFingers();
  ReleaseReport report;
  report.num_contacts = static_cast<int>(grasping.size());
  report.d_star.assign(config.num_fingers(), 0.0);
  ForceClosureWorkspace workspace(
      std::max(1, report.num_contacts * PrimitiveWrenchesPerContact(options.contact)),
      options.force_closure);
  const WrenchScale scale = WrenchScale::FromObject(object);
  std::vector<PointContact> others;
  others.reserve(grasping.size());
  for (int f : grasping) {
    others.clear();
    for (int g : grasping) {
      // Inward normals, as ValidityChecker builds them.
      if (g != f) others.push_back({config.contacts[g]->p_OS, -config.contacts[g]->n_O});
    }
    const ForceClosureResult fc = TestForceClosureWithMargin(others, options, scale, &workspace);
    report.d_star[f] = fc.d_star;
    if (fc.force_closure) report.fingers.push_back(f);
  }
  return report;
}

ConfigurationCheckReport CheckAll(ValidityChecker* checker, ManipulationConfiguration* config) {
  const HandModel& hand = checker->hand();
  const int n = hand.num_fingers();
  DEXPLAN_DEMAND(config->num_fingers() == n);
  ConfigurationCheckReport report;
  report.reach.assign(n, 0.0);
  for (int f = 0; f < n; ++f) {
    if (config->grasping(f)) {
      const ValidityReport ik = checker->SolveFinger(config, f);
      const SurfacePoint& contact = *config->contacts[f];
      report.reach[f] = (FingertipPosition(hand, f, config->q[f]) -
                         config->X_WO * hand.finger(f).TipCentreAt(contact.p_OS, contact.n_O))
                            .norm();
      if (!ik.valid()) report.failures.push_back(ik);
    } else if (!hand.WithinLimits(f, config->q[f], 1e-9)) {
      ValidityReport limits;
      limits.failure = ValidityFailure::kJointLimits;
      limits.finger = f;
      report.failures.push_back(limits);
    }
  }
  const ValidityReport fc = checker->CheckForceClosure(*config);
  report.d_star = fc.d_star;
  report.force_closure = fc.valid();
  if (!fc.valid()) report.failures.push_back(fc);
  checker->PlaceInWorld(*config);
  for (const CollisionReport& pair : checker->collision_world().CollidingPairs()) {
    ValidityReport collision;
    collision.failure = ValidityFailure::kCollision;
    collision.a = pair.a;
    collision.b = pair.b;
    report.failures.push_back(collision);
  }
  report.release = CheckReleasable(checker->object(), *config, checker->options());
  return report;
}

}  // namespace dexplan
