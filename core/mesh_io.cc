// SPDX-License-Identifier: BSD-3-Clause
// PLACEHOLDER: being implemented (issue 2). Every function aborts until then.
#include "core/config_node.h"
#include "core/errors.h"
#include "core/object_model.h"

namespace dexplan {

TriangleMesh LoadMeshFile(const std::filesystem::path&, double) { DEXPLAN_DEMAND(false); }
ObjectModel LoadObject(const ConfigNode&) { DEXPLAN_DEMAND(false); }

}  // namespace dexplan
