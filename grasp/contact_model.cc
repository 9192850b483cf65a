// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/contact_model.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/option_table.h"

namespace dexplan {

std::string_view ToString(ContactType type) {
  switch (type) {
    case ContactType::kPointWithFriction:
      return "point_with_friction";
    case ContactType::kSoftFinger:
      return "soft_finger";
    case ContactType::kFrictionless:
      return "frictionless";
  }
  return "unknown";
}

ContactType ParseContactType(std::string_view name, const std::string& where) {
  for (ContactType type : {ContactType::kPointWithFriction, ContactType::kSoftFinger,
                           ContactType::kFrictionless}) {
    if (ToString(type) == name) return type;
  }
  throw InputError(fmt::format(
      "{}: expected point_with_friction, soft_finger or frictionless, got '{}'", where, name));
}

const OptionTable<ContactModelOptions>& ContactModelOptionsTable() {
  static const OptionTable<ContactModelOptions> table = [] {
    std::vector<std::pair<std::string, ContactType>> types;
    for (ContactType type : {ContactType::kPointWithFriction, ContactType::kSoftFinger,
                             ContactType::kFrictionless}) {
      types.emplace_back(ToString(type), type);
    }
    OptionTable<ContactModelOptions> t;
    t.Choice("type", &ContactModelOptions::type, std::move(types))
        .Number("mu", &ContactModelOptions::mu, NonNegative())
        .Integer("cone_edges", &ContactModelOptions::cone_edges, AtLeast(3))
        .Number("torsional_friction", &ContactModelOptions::torsional_friction, NonNegative())
        .Number("cone_phase", &ContactModelOptions::cone_phase,
                Interval(-std::numeric_limits<double>::infinity(), false,
                         std::numeric_limits<double>::infinity(), false, "a finite angle (rad)"));
    return t;
  }();
  return table;
}

void ContactModelOptions::Validate(const std::string& where) const {
  ContactModelOptionsTable().Validate(*this, where);
}

}  // namespace dexplan
