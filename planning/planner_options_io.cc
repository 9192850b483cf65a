// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner_options_io.h"

#include <string>

#include "core/option_table.h"

namespace dexplan {

DmpPlannerOptions ReadDmpPlannerOptions(const ConfigNode& node, const DmpPlannerOptions& base) {
  DmpPlannerOptions o = base;
  if (node.IsNull()) return o;
  if (!node.IsMap()) node.Fail("a mapping of planner options");
  const OptionTable<DmpPlannerOptions>& table = DmpPlannerOptionsTable();
  table.Read(node, &o);
  table.Validate(o, node.key_path().empty() ? node.file() + ": " : node.Where());
  return o;
}

std::string WriteDmpPlannerOptions(const DmpPlannerOptions& options) {
  std::string yaml;
  DmpPlannerOptionsTable().Write(options, "", &yaml);
  return yaml;
}

DmpPlannerOptions LoadDmpPlannerOptions(const std::filesystem::path& file,
                                        const DmpPlannerOptions& base) {
  return ReadDmpPlannerOptions(ConfigNode::LoadFile(file), base);
}

}  // namespace dexplan
