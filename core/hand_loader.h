// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/hand_model.h"

namespace dexplan {

class ConfigNode;

/// Loads a hand from a YAML file: either the native format (docs/hand-format.md), or a URDF
/// reference (`urdf:` key) with a YAML list naming each finger's tip link and tip offset.
/// Throws InputError naming file, line and key on bad input.
HandModel LoadHandFile(const std::filesystem::path& file);

/// Loads a hand from a YAML node (native or URDF-reference format, as LoadHandFile()).
HandModel LoadHand(const ConfigNode& node);

/// One finger of a URDF hand: its name, the URDF link that carries the fingertip, the tip
/// offset in that link's frame (m) and the tip stretch length (FingerModel::tip_length, m).
struct UrdfFingerSpec {
  std::string name;
  std::string tip_link;
  Eigen::Vector3d tip_offset = Eigen::Vector3d::Zero();
  double tip_length = 0.0;
  /// Fingertip sphere radius (m, FingerModel::tip_radius); the tip offset is its centre.
  double tip_radius = 0.0;
  /// Take the tip point and radius from the tip link's one sphere collision element
  /// (`tip_radius: sphere`) instead of tip_offset and tip_radius.
  bool tip_from_sphere = false;
};

/// Loads a hand from a URDF file. `fingers` gives, per finger, its name, the URDF link that
/// carries the fingertip and the tip offset in that link's frame; the chain of each finger
/// runs from `root_link` (empty: the URDF root) to its tip link. Revolute joints become
/// finger joints; fixed joints fold into the finger base (before the first revolute joint),
/// into the next joint origin (between two), or into the tip point and capsules (after the
/// last); cylinders and spheres become capsules; the root link's box collision (if any)
/// becomes the palm. Throws InputError naming the file on bad input.
HandModel LoadHandFromUrdf(const std::filesystem::path& urdf_file, const std::string& root_link,
                           const std::vector<UrdfFingerSpec>& fingers,
                           const Eigen::Isometry3d& X_WH = Eigen::Isometry3d::Identity());

}  // namespace dexplan
