// SPDX-License-Identifier: BSD-3-Clause
#include "core/hand_model.h"

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/errors.h"

namespace dexplan {
namespace {

bool IsFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

void ValidateFinger(FingerModel* finger, int index, const std::string& source) {
  const std::string where = fmt::format("{}: finger {} ('{}')", source, index, finger->name);
  if (finger->name.empty()) {
    throw InputError(fmt::format("{}: finger {}: expected a non-empty name", source, index));
  }
  const int n = finger->num_joints();
  if (n < 1 || n > kMaxFingerJoints) {
    throw InputError(
        fmt::format("{}: expected 1 to {} joints, got {}", where, kMaxFingerJoints, n));
  }
  if (!IsFinite(finger->X_HB)) {
    throw InputError(fmt::format("{}: base pose: expected finite numbers", where));
  }
  for (JointModel& joint : finger->joints) {
    const std::string joint_where = fmt::format("{}: joint '{}'", where, joint.name);
    if (!IsFinite(joint.X_PJ)) {
      throw InputError(fmt::format("{}: origin: expected finite numbers", joint_where));
    }
    const double axis_norm = joint.axis_J.norm();
    if (!std::isfinite(axis_norm) || axis_norm < 1e-12) {
      throw InputError(fmt::format("{}: axis: expected a finite nonzero vector", joint_where));
    }
    joint.axis_J /= axis_norm;
    if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper) || joint.lower > joint.upper) {
      throw InputError(fmt::format(
          "{}: limits: expected finite [lower, upper] with lower <= upper, got [{}, {}]",
          joint_where, joint.lower, joint.upper));
    }
  }
  for (std::size_t c = 0; c < finger->capsules.size(); ++c) {
    const Capsule& capsule = finger->capsules[c];
    if (capsule.link < 0 || capsule.link >= n) {
      throw InputError(fmt::format("{}: capsule {}: link index {} is not in [0, {})", where, c,
                                   capsule.link, n));
    }
    if (!capsule.p_La.allFinite() || !capsule.p_Lb.allFinite()) {
      throw InputError(fmt::format("{}: capsule {}: expected finite endpoints", where, c));
    }
    if (!std::isfinite(capsule.radius) || capsule.radius < 0.0) {
      throw InputError(fmt::format("{}: capsule {}: expected a finite radius >= 0, got {}", where,
                                   c, capsule.radius));
    }
  }
  if (!finger->p_LT.allFinite()) {
    throw InputError(fmt::format("{}: tip point: expected finite numbers", where));
  }
  if (!std::isfinite(finger->tip_length) || finger->tip_length < 0.0) {
    throw InputError(fmt::format("{}: tip length: expected a finite number >= 0, got {}", where,
                                 finger->tip_length));
  }
  if (!std::isfinite(finger->tip_radius) || finger->tip_radius < 0.0) {
    throw InputError(fmt::format("{}: tip radius: expected a finite number >= 0, got {}", where,
                                 finger->tip_radius));
  }
}

}  // namespace

HandModel::HandModel(std::string name, Eigen::Isometry3d X_WH, PalmModel palm,
                     std::vector<FingerModel> fingers, const std::string& source)
    : name_(std::move(name)), X_WH_(X_WH), palm_(std::move(palm)), fingers_(std::move(fingers)) {
  if (fingers_.empty()) {
    throw InputError(fmt::format("{}: expected at least one finger", source));
  }
  if (!IsFinite(X_WH_)) {
    throw InputError(fmt::format("{}: palm pose: expected finite numbers", source));
  }
  if (!IsFinite(palm_.X_HBox) || !palm_.size.allFinite() || (palm_.size.array() < 0.0).any()) {
    throw InputError(
        fmt::format("{}: palm box: expected a finite pose and finite sizes >= 0", source));
  }
  std::set<std::string> names;
  for (int i = 0; i < num_fingers(); ++i) {
    ValidateFinger(&fingers_[i], i, source);
    // The fingertip sphere joins the collision geometry (replacing one a copied finger
    // already carries).
    std::vector<Capsule>& capsules = fingers_[i].capsules;
    std::erase_if(capsules, [](const Capsule& c) { return c.is_tip; });
    if (fingers_[i].tip_radius > 0.0) {
      capsules.push_back({fingers_[i].num_joints() - 1, fingers_[i].p_LT, fingers_[i].p_LT,
                          fingers_[i].tip_radius, /*is_tip=*/true});
    }
    if (!names.insert(fingers_[i].name).second) {
      throw InputError(fmt::format("{}: finger name '{}' is used twice", source, fingers_[i].name));
    }
  }
}

int HandModel::total_joints() const {
  int total = 0;
  for (const FingerModel& finger : fingers_) total += finger.num_joints();
  return total;
}

int HandModel::FindFinger(std::string_view name) const {
  for (int i = 0; i < num_fingers(); ++i) {
    if (fingers_[i].name == name) return i;
  }
  return -1;
}

FingerJointVector HandModel::LowerLimits(int finger) const {
  const FingerModel& f = fingers_.at(finger);
  FingerJointVector q(f.num_joints());
  for (int k = 0; k < f.num_joints(); ++k) q[k] = f.joints[k].lower;
  return q;
}

FingerJointVector HandModel::UpperLimits(int finger) const {
  const FingerModel& f = fingers_.at(finger);
  FingerJointVector q(f.num_joints());
  for (int k = 0; k < f.num_joints(); ++k) q[k] = f.joints[k].upper;
  return q;
}

FingerJointVector HandModel::MidConfiguration(int finger) const {
  const FingerModel& f = fingers_.at(finger);
  FingerJointVector q(f.num_joints());
  for (int k = 0; k < f.num_joints(); ++k) {
    q[k] = 0.5 * (f.joints[k].lower + f.joints[k].upper);
  }
  return q;
}

bool HandModel::WithinLimits(int finger, const Eigen::Ref<const Eigen::VectorXd>& q,
                             double tol) const {
  const FingerModel& f = fingers_.at(finger);
  DEXPLAN_DEMAND(q.size() == f.num_joints());
  for (int k = 0; k < f.num_joints(); ++k) {
    // Written so that NaN is outside the limits.
    if (!(q[k] >= f.joints[k].lower - tol && q[k] <= f.joints[k].upper + tol)) return false;
  }
  return true;
}

void UpdateFingerKinematics(const HandModel& model, int finger,
                            const Eigen::Ref<const Eigen::VectorXd>& q, FingerData* data) {
  DEXPLAN_DEMAND(data != nullptr);
  DEXPLAN_DEMAND(finger >= 0 && finger < model.num_fingers());
  const FingerModel& f = model.finger(finger);
  const int n = f.num_joints();
  DEXPLAN_DEMAND(q.size() == n);
  data->num_joints = n;
  Eigen::Isometry3d X_WP = model.X_WH() * f.X_HB;
  for (int k = 0; k < n; ++k) {
    const JointModel& joint = f.joints[k];
    const Eigen::Isometry3d X_WJ = X_WP * joint.X_PJ;
    data->p_WJ[k] = X_WJ.translation();
    data->axis_W[k] = X_WJ.linear() * joint.axis_J;
    data->X_WL[k] = X_WJ * Eigen::AngleAxisd(q[k], joint.axis_J);
    X_WP = data->X_WL[k];
  }
  data->p_WT = data->X_WL[n - 1] * f.p_LT;
}

Eigen::Vector3d FingertipPosition(const HandModel& model, int finger,
                                  const Eigen::Ref<const Eigen::VectorXd>& q) {
  DEXPLAN_DEMAND(finger >= 0 && finger < model.num_fingers());
  const FingerModel& f = model.finger(finger);
  const int n = f.num_joints();
  DEXPLAN_DEMAND(q.size() == n);
  Eigen::Isometry3d X_WL = model.X_WH() * f.X_HB;
  for (int k = 0; k < n; ++k) {
    X_WL = X_WL * f.joints[k].X_PJ * Eigen::AngleAxisd(q[k], f.joints[k].axis_J);
  }
  return X_WL * f.p_LT;
}

void FingertipJacobian(const FingerData& data, FingerJacobian* J_WT) {
  DEXPLAN_DEMAND(J_WT != nullptr);
  DEXPLAN_DEMAND(data.num_joints >= 1 && data.num_joints <= kMaxFingerJoints);
  J_WT->resize(3, data.num_joints);
  for (int k = 0; k < data.num_joints; ++k) {
    J_WT->col(k) = data.axis_W[k].cross(data.p_WT - data.p_WJ[k]);
  }
}

}  // namespace dexplan
