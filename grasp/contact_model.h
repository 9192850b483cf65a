// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string>
#include <string_view>

namespace dexplan {

template <typename Options>
class OptionTable;

/// How a fingertip contact transmits force to the object.
enum class ContactType {
  kPointWithFriction,  ///< Coulomb friction cone, linearised with `cone_edges` edges
  kSoftFinger,         ///< point with friction plus torsional friction |tau_n| <= gamma f_n
  kFrictionless,       ///< normal force only
};

/// Stable lower-case name (`point_with_friction`, `soft_finger`, `frictionless`).
std::string_view ToString(ContactType type);
/// Parses a name written by ToString(); throws InputError naming `where` otherwise.
ContactType ParseContactType(std::string_view name, const std::string& where);

/// Contact model parameters shared by every contact of a grasp.
struct ContactModelOptions {
  ContactType type = ContactType::kPointWithFriction;
  /// Coulomb friction coefficient (dimensionless, >= 0); 0.8 is the seed paper's.
  double mu = 0.8;
  /// Edges of the linearised friction cone (>= 3); the edges lie on the true cone.
  int cone_edges = 8;
  /// Torsional friction coefficient gamma (m) of the soft-finger model, >= 0.
  double torsional_friction = 0.0;
  /// Angle (rad, finite) of the first cone edge about the normal, from the contact frame's
  /// t1 (MakeContactFrame): edges at cone_phase + 2 pi j / cone_edges. Turning the cone by
  /// half an edge spacing shows whether a verdict depends on where the edges happen to lie.
  double cone_phase = 0.0;

  /// Throws InputError naming `where` if a field is out of range.
  void Validate(const std::string& where) const;
};

/// The fields of ContactModelOptions: YAML keys and accepted values (core/option_table.h).
const OptionTable<ContactModelOptions>& ContactModelOptionsTable();

}  // namespace dexplan
