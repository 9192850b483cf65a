// SPDX-License-Identifier: BSD-3-Clause
// PLACEHOLDER: being implemented (issue 2). Every function aborts until then.
#include "core/errors.h"
#include "core/object_model.h"

namespace dexplan {

TriangleMesh MakeIcosphere(double, int) { DEXPLAN_DEMAND(false); }
TriangleMesh MakeBox(const Eigen::Vector3d&) { DEXPLAN_DEMAND(false); }
TriangleMesh MakePencil(double, double, double) { DEXPLAN_DEMAND(false); }

}  // namespace dexplan
