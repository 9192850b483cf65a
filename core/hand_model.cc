// SPDX-License-Identifier: BSD-3-Clause
#include "core/hand_model.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/errors.h"

namespace dexplan {
namespace {

bool IsFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

// Checks the coupled joints and fills the finger's coordinate maps and coordinate limits.
void ResolveCoupling(FingerModel* finger, const std::string& where) {
  const int n = finger->num_links();
  finger->coordinate_joints.clear();
  finger->joint_coordinates.assign(n, -1);
  for (int k = 0; k < n; ++k) {
    if (finger->joints[k].coupled()) continue;
    finger->joint_coordinates[k] = static_cast<int>(finger->coordinate_joints.size());
    finger->coordinate_joints.push_back(k);
  }
  finger->coordinate_lower.clear();
  finger->coordinate_upper.clear();
  for (int k : finger->coordinate_joints) {
    finger->coordinate_lower.push_back(finger->joints[k].lower);
    finger->coordinate_upper.push_back(finger->joints[k].upper);
  }
  for (int k = 0; k < n; ++k) {
    const JointModel& joint = finger->joints[k];
    if (!joint.coupled()) continue;
    const std::string joint_where = fmt::format("{}: joint '{}'", where, joint.name);
    if (joint.mimic >= n || joint.mimic == k || finger->joints[joint.mimic].coupled()) {
      throw InputError(fmt::format(
          "{}: mimic: expected another joint of the same finger that is not coupled itself",
          joint_where));
    }
    const double a = joint.mimic_multiplier, b = joint.mimic_offset;
    if (!std::isfinite(a) || a == 0.0 || !std::isfinite(b)) {
      throw InputError(fmt::format(
          "{}: mimic: expected a finite nonzero multiplier and a finite offset, got {} and {}",
          joint_where, a, b));
    }
    const int c = finger->joint_coordinates[joint.mimic];
    finger->joint_coordinates[k] = c;
    // a q + b within [lower, upper]: q within [(lower - b) / a, (upper - b) / a], reversed for
    // a < 0.
    const double q1 = (joint.lower - b) / a, q2 = (joint.upper - b) / a;
    double& lo = finger->coordinate_lower[c];
    double& hi = finger->coordinate_upper[c];
    lo = std::max(lo, std::min(q1, q2));
    hi = std::min(hi, std::max(q1, q2));
    if (lo > hi) {
      throw InputError(fmt::format(
          "{}: its limits [{}, {}] and joint '{}''s limits leave no angle for joint '{}' (rad)",
          joint_where, joint.lower, joint.upper, finger->joints[joint.mimic].name,
          finger->joints[joint.mimic].name));
    }
  }
}

void ValidateFinger(FingerModel* finger, int index, const std::string& source) {
  const std::string where = fmt::format("{}: finger {} ('{}')", source, index, finger->name);
  if (finger->name.empty()) {
    throw InputError(fmt::format("{}: finger {}: expected a non-empty name", source, index));
  }
  const int n = finger->num_links();
  if (n < 1 || n > kMaxFingerJoints) {
    throw InputError(
        fmt::format("{}: expected 1 to {} joints, got {}", where, kMaxFingerJoints, n));
  }
  if (finger->num_joints() < 1) {
    throw InputError(fmt::format("{}: expected at least one joint that is not coupled", where));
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
  ResolveCoupling(finger, where);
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
      capsules.push_back({fingers_[i].num_links() - 1, fingers_[i].p_LT, fingers_[i].p_LT,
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
  for (int k = 0; k < q.size(); ++k) q[k] = f.coordinate_lower[k];
  return q;
}

FingerJointVector HandModel::UpperLimits(int finger) const {
  const FingerModel& f = fingers_.at(finger);
  FingerJointVector q(f.num_joints());
  for (int k = 0; k < q.size(); ++k) q[k] = f.coordinate_upper[k];
  return q;
}

FingerJointVector HandModel::MidConfiguration(int finger) const {
  const FingerModel& f = fingers_.at(finger);
  FingerJointVector q(f.num_joints());
  for (int k = 0; k < q.size(); ++k) {
    q[k] = 0.5 * (f.coordinate_lower[k] + f.coordinate_upper[k]);
  }
  return q;
}

bool HandModel::WithinLimits(int finger, const Eigen::Ref<const Eigen::VectorXd>& q,
                             double tol) const {
  const FingerModel& f = fingers_.at(finger);
  DEXPLAN_DEMAND(q.size() == f.num_joints());
  for (int k = 0; k < q.size(); ++k) {
    // Written so that NaN is outside the limits.
    if (!(q[k] >= f.coordinate_lower[k] - tol && q[k] <= f.coordinate_upper[k] + tol)) {
      return false;
    }
  }
  return true;
}

namespace {

// Angle of chain joint k at joint vector q.
double JointAngle(const FingerModel& f, int k, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const JointModel& joint = f.joints[k];
  if (!joint.coupled()) return q[f.joint_coordinates[k]];
  return joint.mimic_multiplier * q[f.joint_coordinates[k]] + joint.mimic_offset;
}

}  // namespace

FingerJointVector FingerModel::JointAngles(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  DEXPLAN_DEMAND(q.size() == num_joints());
  DEXPLAN_DEMAND(static_cast<int>(joint_coordinates.size()) == num_links());
  FingerJointVector angles(num_links());
  for (int k = 0; k < num_links(); ++k) angles[k] = JointAngle(*this, k, q);
  return angles;
}

void UpdateFingerKinematics(const HandModel& model, int finger,
                            const Eigen::Ref<const Eigen::VectorXd>& q, FingerData* data) {
  DEXPLAN_DEMAND(data != nullptr);
  DEXPLAN_DEMAND(finger >= 0 && finger < model.num_fingers());
  const FingerModel& f = model.finger(finger);
  const int n = f.num_links();
  DEXPLAN_DEMAND(q.size() == f.num_joints());
  data->num_joints = n;
  data->num_coordinates = static_cast<int>(q.size());
  Eigen::Isometry3d X_WP = model.X_WH() * f.X_HB;
  for (int k = 0; k < n; ++k) {
    const JointModel& joint = f.joints[k];
    const Eigen::Isometry3d X_WJ = X_WP * joint.X_PJ;
    data->p_WJ[k] = X_WJ.translation();
    data->axis_W[k] = X_WJ.linear() * joint.axis_J;
    data->X_WL[k] = X_WJ * Eigen::AngleAxisd(JointAngle(f, k, q), joint.axis_J);
    data->coordinate[k] = f.joint_coordinates[k];
    data->scale[k] = joint.coupled() ? joint.mimic_multiplier : 1.0;
    X_WP = data->X_WL[k];
  }
  data->p_WT = data->X_WL[n - 1] * f.p_LT;
}

Eigen::Vector3d FingertipPosition(const HandModel& model, int finger,
                                  const Eigen::Ref<const Eigen::VectorXd>& q) {
  DEXPLAN_DEMAND(finger >= 0 && finger < model.num_fingers());
  const FingerModel& f = model.finger(finger);
  const int n = f.num_links();
  DEXPLAN_DEMAND(q.size() == f.num_joints());
  Eigen::Isometry3d X_WL = model.X_WH() * f.X_HB;
  for (int k = 0; k < n; ++k) {
    X_WL = X_WL * f.joints[k].X_PJ * Eigen::AngleAxisd(JointAngle(f, k, q), f.joints[k].axis_J);
  }
  return X_WL * f.p_LT;
}

void FingertipJacobian(const FingerData& data, FingerJacobian* J_WT) {
  DEXPLAN_DEMAND(J_WT != nullptr);
  DEXPLAN_DEMAND(data.num_joints >= 1 && data.num_joints <= kMaxFingerJoints);
  DEXPLAN_DEMAND(data.num_coordinates >= 1 && data.num_coordinates <= data.num_joints);
  if (data.num_coordinates == data.num_joints) {
    // No coupled joints: column k is joint k's.
    J_WT->resize(3, data.num_joints);
    for (int k = 0; k < data.num_joints; ++k) {
      J_WT->col(k) = data.axis_W[k].cross(data.p_WT - data.p_WJ[k]);
    }
    return;
  }
  J_WT->setZero(3, data.num_coordinates);
  for (int k = 0; k < data.num_joints; ++k) {
    J_WT->col(data.coordinate[k]) += data.scale[k] * data.axis_W[k].cross(data.p_WT - data.p_WJ[k]);
  }
}

void FingertipHessian(const FingerData& data, const Eigen::Vector3d& mu, FingerHessian* H) {
  DEXPLAN_DEMAND(H != nullptr);
  DEXPLAN_DEMAND(data.num_coordinates >= 1 && data.num_coordinates <= data.num_joints);
  H->setZero(data.num_coordinates, data.num_coordinates);
  // d²p / dθ_k dθ_l = a_k × (a_l × (p − o_l)) for k <= l (the chain's order).
  for (int l = 0; l < data.num_joints; ++l) {
    const Eigen::Vector3d a_l_cross_r = data.axis_W[l].cross(data.p_WT - data.p_WJ[l]);
    for (int k = 0; k <= l; ++k) {
      const double value = mu.dot(data.axis_W[k].cross(a_l_cross_r));
      const int i = data.coordinate[k], j = data.coordinate[l];
      const double scaled = data.scale[k] * data.scale[l] * value;
      (*H)(i, j) += scaled;
      if (k != l) (*H)(j, i) += scaled;
    }
  }
}

}  // namespace dexplan
