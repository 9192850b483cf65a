// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>

#include "core/config_node.h"
#include "planning/planner_options.h"

namespace dexplan {

/// Reads planner options from a YAML mapping (docs/bench-format.md, "Planner options"): every
/// key is a field of DmpPlannerOptions or of one of its nested option structs, spelled as the
/// C++ field (`alpha_start`, `validity: {contact: {mu: 0.5}}`, `local: {finger_motion:
/// {max_iterations: 500}}`, ...); enums by their lower-case names (`decomposition: dichotomic`).
/// Keys that are absent keep their value in `base` (by default the documented defaults).
/// An empty mapping `{}` or a null value gives `base` unchanged.
///
/// Infinity, where a field accepts it, is written `.inf`. DmpPlannerOptionsTable() lists
/// the keys.
/// @param base the values of absent keys.
/// @throws InputError naming the file, line and key for an unknown key, a value of the wrong
/// type or out of its range, and the result's Validate() error (naming the file and the
/// key path) for a rule between fields such as `validity.ik.max_damping` >=
/// `initial_damping`.
DmpPlannerOptions ReadDmpPlannerOptions(const ConfigNode& node,
                                        const DmpPlannerOptions& base = {});

/// ReadDmpPlannerOptions() of a YAML file's root.
/// @throws InputError if the file cannot be read or its content is invalid.
DmpPlannerOptions LoadDmpPlannerOptions(const std::filesystem::path& file,
                                        const DmpPlannerOptions& base = {});

/// Every option of `options` as a YAML mapping (block style, nested structs indented, in
/// the order of DmpPlannerOptionsTable()) that ReadDmpPlannerOptions() reads back to the
/// same values, doubles bit for bit (shortest round-trip decimals, `.inf` for infinity).
std::string WriteDmpPlannerOptions(const DmpPlannerOptions& options);

}  // namespace dexplan
