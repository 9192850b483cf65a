// SPDX-License-Identifier: BSD-3-Clause
// PLACEHOLDER: being implemented (issue 2). Every function aborts until then.
#include "core/config_node.h"
#include "core/errors.h"
#include "core/hand_model.h"

namespace dexplan {

HandModel LoadHandFile(const std::filesystem::path&) { DEXPLAN_DEMAND(false); }
HandModel LoadHand(const ConfigNode&) { DEXPLAN_DEMAND(false); }
HandModel LoadHandFromUrdf(const std::filesystem::path&, const std::string&,
                           const std::vector<UrdfFingerSpec>&, const Eigen::Isometry3d&) {
  DEXPLAN_DEMAND(false);
}

}  // namespace dexplan
