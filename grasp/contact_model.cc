// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/contact_model.h"

#include <cmath>

#include <fmt/format.h>

#include "core/errors.h"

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

void ContactModelOptions::Validate(const std::string& where) const {
  if (!std::isfinite(mu) || mu < 0.0) {
    throw InputError(fmt::format("{}: mu: expected a finite number >= 0, got {}", where, mu));
  }
  if (cone_edges < 3) {
    throw InputError(
        fmt::format("{}: cone_edges: expected an integer >= 3, got {}", where, cone_edges));
  }
  if (!std::isfinite(torsional_friction) || torsional_friction < 0.0) {
    throw InputError(fmt::format(
        "{}: torsional_friction: expected a finite number >= 0, got {}", where,
        torsional_friction));
  }
}

}  // namespace dexplan
