// SPDX-License-Identifier: BSD-3-Clause
// PLACEHOLDER: being implemented (issue 2). Every function aborts until then.
#include "core/object_model.h"

#include "core/errors.h"

namespace dexplan {

ObjectModel::ObjectModel(std::string, TriangleMesh, const std::string&,
                         std::optional<Eigen::Vector3d>, std::optional<double>) {
  DEXPLAN_DEMAND(false);
}
SurfacePoint ObjectModel::SampleSurface(RandomGenerator*) const { DEXPLAN_DEMAND(false); }
ClosestPoint ObjectModel::FindClosestPoint(const Eigen::Vector3d&) const {
  DEXPLAN_DEMAND(false);
}
std::optional<SurfacePoint> ObjectModel::RadialRayCast(const Eigen::Vector3d&) const {
  DEXPLAN_DEMAND(false);
}

}  // namespace dexplan
