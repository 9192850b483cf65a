// SPDX-License-Identifier: BSD-3-Clause
#include "core/problem.h"

#include "core/errors.h"

namespace dexplan {

const Contact* Grasp::Find(int) const { DEXPLAN_DEMAND(false); }
std::vector<int> Grasp::Fingers() const { DEXPLAN_DEMAND(false); }
Problem LoadProblem(const std::filesystem::path&) { DEXPLAN_DEMAND(false); }

}  // namespace dexplan
