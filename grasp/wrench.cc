// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/wrench.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "core/errors.h"
#include "core/object_model.h"

namespace dexplan {

ContactFrame MakeContactFrame(const Eigen::Vector3d& n) {
  ContactFrame frame;
  frame.n = n;
  frame.t1 = n.unitOrthogonal();
  frame.t2 = n.cross(frame.t1);
  return frame;
}

WrenchScale WrenchScale::FromObject(const ObjectModel& object) {
  WrenchScale scale;
  scale.p_OR = object.reference_point();
  scale.rho = object.rho();
  return scale;
}

void WrenchScale::Validate(const std::string& where) const {
  if (!p_OR.allFinite()) {
    throw InputError(fmt::format("{}: center: expected 3 finite numbers, got [{}, {}, {}]", where,
                                 p_OR.x(), p_OR.y(), p_OR.z()));
  }
  if (!std::isfinite(rho) || rho <= 0.0) {
    throw InputError(fmt::format("{}: rho: expected a finite number > 0 (m), got {}", where, rho));
  }
}

int PrimitiveWrenchesPerContact(const ContactModelOptions& model) {
  switch (model.type) {
    case ContactType::kPointWithFriction:
      return model.cone_edges;
    case ContactType::kSoftFinger:
      return 2 * model.cone_edges;
    case ContactType::kFrictionless:
      return 1;
  }
  return 0;
}

void ValidateContacts(std::span<const PointContact> contacts, const std::string& where) {
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const PointContact& c = contacts[i];
    if (!c.p_OC.allFinite()) {
      throw InputError(fmt::format("{}: contacts[{}].point: expected 3 finite numbers", where, i));
    }
    if (!c.n_O.allFinite()) {
      throw InputError(fmt::format("{}: contacts[{}].normal: expected 3 finite numbers", where, i));
    }
    const double norm = c.n_O.norm();
    if (std::abs(norm - 1.0) > 1e-6) {
      throw InputError(fmt::format(
          "{}: contacts[{}].normal: expected a unit vector (to 1e-6), got length {:.9g}", where, i,
          norm));
    }
  }
}

int ComputePrimitiveWrenches(std::span<const PointContact> contacts,
                             const ContactModelOptions& model, const WrenchScale& scale,
                             WrenchMatrix* W) {
  const int per_contact = PrimitiveWrenchesPerContact(model);
  const int num_wrenches = static_cast<int>(contacts.size()) * per_contact;
  if (W->cols() < num_wrenches) W->resize(6, num_wrenches);
  const double inv_rho = 1.0 / scale.rho;
  const int m = model.cone_edges;
  // Rotating (cos, sin) by a fixed step costs one sincos per call instead of one per edge;
  // the rounding it accumulates (~m * 1e-16) is far below every tolerance downstream.
  const double step = 2.0 * std::numbers::pi / m;
  const double cos_step = std::cos(step);
  const double sin_step = std::sin(step);
  // The first edge's angle (exactly 1 and 0 for the default phase 0).
  const double cos_phase = model.cone_phase == 0.0 ? 1.0 : std::cos(model.cone_phase);
  const double sin_phase = model.cone_phase == 0.0 ? 0.0 : std::sin(model.cone_phase);
  int col = 0;
  for (const PointContact& contact : contacts) {
    const Eigen::Vector3d r = (contact.p_OC - scale.p_OR) * inv_rho;
    if (model.type == ContactType::kFrictionless) {
      W->col(col).head<3>() = contact.n_O;
      W->col(col).tail<3>() = r.cross(contact.n_O);
      ++col;
      continue;
    }
    const ContactFrame frame = MakeContactFrame(contact.n_O);
    const Eigen::Vector3d mu_t1 = model.mu * frame.t1;
    const Eigen::Vector3d mu_t2 = model.mu * frame.t2;
    const Eigen::Vector3d torsion = (model.torsional_friction * inv_rho) * contact.n_O;
    double cos_theta = cos_phase;
    double sin_theta = sin_phase;
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d f = contact.n_O + cos_theta * mu_t1 + sin_theta * mu_t2;
      const Eigen::Vector3d tau = r.cross(f);
      if (model.type == ContactType::kSoftFinger) {
        W->col(col).head<3>() = f;
        W->col(col).tail<3>() = tau + torsion;
        W->col(col + 1).head<3>() = f;
        W->col(col + 1).tail<3>() = tau - torsion;
        col += 2;
      } else {
        W->col(col).head<3>() = f;
        W->col(col).tail<3>() = tau;
        ++col;
      }
      const double c_next = cos_theta * cos_step - sin_theta * sin_step;
      sin_theta = sin_theta * cos_step + cos_theta * sin_step;
      cos_theta = c_next;
    }
  }
  return num_wrenches;
}

WrenchMatrix GraspWrenchMatrix(std::span<const PointContact> contacts,
                               const ContactModelOptions& model, const WrenchScale& scale,
                               const std::string& where) {
  ValidateContacts(contacts, where);
  model.Validate(where);
  scale.Validate(where);
  WrenchMatrix W(6, static_cast<int>(contacts.size()) * PrimitiveWrenchesPerContact(model));
  ComputePrimitiveWrenches(contacts, model, scale, &W);
  return W;
}

}  // namespace dexplan
