// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <span>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grasp/contact_model.h"

namespace dexplan {

class ObjectModel;

/// One contact of a grasp for wrench computations: a point on the object and the unit
/// contact normal pointing INTO the object (the direction of the normal force the finger
/// applies), both in the object frame O.
struct PointContact {
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();   ///< contact point (m)
  Eigen::Vector3d n_O = -Eigen::Vector3d::UnitZ();  ///< unit inward normal
};

/// The contact frame: unit inward normal n and tangents t1, t2 with (t1, t2, n)
/// right-handed and orthonormal.
struct ContactFrame {
  Eigen::Vector3d t1;
  Eigen::Vector3d t2;
  Eigen::Vector3d n;
};

/// The contact frame of a unit normal `n`: t1 = n.unitOrthogonal() (Eigen's choice: for n
/// not along z, t1 is the horizontal direction z × n / |z × n|), t2 = n × t1. Deterministic,
/// so a grasp's cone edges (and its eps values) are reproducible; contacts on a sphere's
/// equator all get a horizontal t1. Precondition: |n| = 1.
ContactFrame MakeContactFrame(const Eigen::Vector3d& n);

/// Torque reference point c and torque scale rho of the wrench space (DESIGN.md §3): a
/// primitive wrench is [f ; (p - c) x f / rho], so forces and scaled torques share a unit.
struct WrenchScale {
  Eigen::Vector3d p_OR = Eigen::Vector3d::Zero();  ///< reference point c in O (m)
  double rho = 1.0;                                ///< torque scale (m), finite, > 0

  /// The object's reference point and rho (its largest vertex distance from c, GraspIt!'s
  /// convention, unless the object file overrides it).
  static WrenchScale FromObject(const ObjectModel& object);
  /// Throws InputError naming `where` if c is not finite or rho is not a finite number > 0.
  void Validate(const std::string& where) const;
};

/// The 6 x N grasp wrench matrix type (rows: force x, y, z; scaled torque x, y, z).
using WrenchMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Number of primitive wrenches one contact contributes: cone_edges (point contact with
/// friction), 2 cone_edges (soft finger: each edge with +gamma and -gamma torsion), 1
/// (frictionless).
int PrimitiveWrenchesPerContact(const ContactModelOptions& model);

/// Throws InputError (`WHERE: contacts[i].normal: ...`) unless every point and normal is
/// finite and every normal has unit length to within 1e-6.
void ValidateContacts(std::span<const PointContact> contacts, const std::string& where);

/// Writes the primitive wrenches of `contacts` into the first N = k *
/// PrimitiveWrenchesPerContact(model) columns of *W, contact by contact, and returns N.
///
/// Edges f_j = n + mu (cos θ_j t1 + sin θ_j t2), θ_j = φ + 2πj/m with φ = model.cone_phase (normal component 1, so the
/// edges lie on the true cone and a unit of "force" is a unit of normal force), wrench
/// w = [f ; (p - c) x f / rho]; soft finger: [f ; ((p - c) x f ± gamma n) / rho];
/// frictionless: [n ; (p - c) x n / rho]. Grows *W only if it has fewer than N columns, so a
/// reused matrix makes this allocation-free. Preconditions (not checked here, for speed):
/// ValidateContacts() and model.Validate() and scale.Validate() would pass.
int ComputePrimitiveWrenches(std::span<const PointContact> contacts,
                             const ContactModelOptions& model, const WrenchScale& scale,
                             WrenchMatrix* W);

/// The grasp wrench matrix W (6 x N, exactly N columns) of `contacts`. Validates the contacts,
/// the model and the scale first (throws InputError naming `where`). Allocates; for tools.
WrenchMatrix GraspWrenchMatrix(std::span<const PointContact> contacts,
                               const ContactModelOptions& model, const WrenchScale& scale,
                               const std::string& where = "grasp");

}  // namespace dexplan
