// SPDX-License-Identifier: BSD-3-Clause
// PLACEHOLDER: being implemented (issue 2). Every function aborts until then.
#include "core/hand_model.h"

#include "core/errors.h"

namespace dexplan {

HandModel::HandModel(std::string, Eigen::Isometry3d, PalmModel, std::vector<FingerModel>,
                     const std::string&) {
  DEXPLAN_DEMAND(false);
}
int HandModel::total_joints() const { DEXPLAN_DEMAND(false); }
int HandModel::FindFinger(std::string_view) const { DEXPLAN_DEMAND(false); }
FingerJointVector HandModel::LowerLimits(int) const { DEXPLAN_DEMAND(false); }
FingerJointVector HandModel::UpperLimits(int) const { DEXPLAN_DEMAND(false); }
FingerJointVector HandModel::MidConfiguration(int) const { DEXPLAN_DEMAND(false); }
bool HandModel::WithinLimits(int, const Eigen::Ref<const Eigen::VectorXd>&, double) const {
  DEXPLAN_DEMAND(false);
}
void UpdateFingerKinematics(const HandModel&, int, const Eigen::Ref<const Eigen::VectorXd>&,
                            FingerData*) {
  DEXPLAN_DEMAND(false);
}
Eigen::Vector3d FingertipPosition(const HandModel&, int,
                                  const Eigen::Ref<const Eigen::VectorXd>&) {
  DEXPLAN_DEMAND(false);
}
void FingertipJacobian(const FingerData&, FingerJacobian*) { DEXPLAN_DEMAND(false); }
void CapsuleSegmentInWorld(const FingerData&, const Capsule&, Eigen::Vector3d*,
                           Eigen::Vector3d*) {
  DEXPLAN_DEMAND(false);
}

}  // namespace dexplan
