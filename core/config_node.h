// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

namespace dexplan {

/// A node of a YAML config file that knows where it came from, so that every error names
/// the file, the line and the key.
///
/// All readers throw InputError with a one-line message of the form
/// `FILE:LINE: KEY: expected WHAT, got 'VALUE'`; numbers must be finite (except for
/// AsDoubleOrInfinity()), unknown keys are rejected by ExpectKeys(), duplicate keys are
/// rejected too. YAML maps onto option structs field by field through these readers (and
/// OptionTable, core/option_table.h).
class ConfigNode {
 public:
  /// Parses a YAML file. Throws InputError if it cannot be read or is not valid YAML.
  static ConfigNode LoadFile(const std::filesystem::path& file);
  /// Parses YAML text; `source_name` stands for the file name in messages.
  static ConfigNode LoadString(const std::string& text, const std::string& source_name);

  /// The file this node came from, as given to LoadFile().
  const std::string& file() const { return *file_; }
  /// Dotted path of this node from the document root, e.g. `start.grasp.index`,
  /// `fingers[2].joints[0]`; empty for the root.
  const std::string& key_path() const { return key_path_; }
  /// 1-based line of this node in its file; 0 when unknown.
  int line() const;
  /// `FILE:LINE: KEY` for messages; LINE is the value's line for a scalar and the key's line
  /// for a map or list.
  std::string Where() const;
  /// As Where(), but with the line of the map key that introduced this node (where a value
  /// starts on a later line than its key); for messages about the key itself.
  std::string WhereKey() const;

  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  bool IsNull() const { return node_.IsNull(); }

  /// True if this is a map that holds `key`.
  bool Has(std::string_view key) const;
  /// The child at `key`. Throws InputError if this is not a map or the key is missing.
  ConfigNode Child(std::string_view key) const;
  /// The child at `key`, or nullopt when absent. Throws if this is not a map.
  std::optional<ConfigNode> Find(std::string_view key) const;
  /// Elements of a sequence. Throws InputError if this is not a sequence.
  std::vector<ConfigNode> Elements() const;
  /// (key, value) pairs of a map in file order. Throws InputError if this is not a map.
  std::vector<std::pair<std::string, ConfigNode>> Entries() const;

  /// Throws unless this is a map whose keys are all in `allowed`, without duplicates; the
  /// message names the unknown key and lists the allowed ones.
  void ExpectKeys(std::initializer_list<std::string_view> allowed) const;
  void ExpectKeys(std::span<const std::string_view> allowed) const;
  /// Throws unless exactly one of `keys` is present; returns it.
  std::string ExpectOneOf(std::initializer_list<std::string_view> keys) const;

  /// Scalar readers of this node.
  double AsDouble() const;
  /// As AsDouble(), but infinities are accepted too, written `.inf` or `-.inf` (YAML's
  /// spelling; also `.Inf`, `.INF`, `+.inf`).
  double AsDoubleOrInfinity() const;
  int AsInt() const;
  bool AsBool() const;
  std::string AsString() const;
  /// A sequence of exactly `size` finite numbers.
  Eigen::VectorXd AsVector(int size) const;
  Eigen::Vector3d AsVector3() const;

  /// Readers of a child; the versions with a fallback return it when the key is absent.
  double GetDouble(std::string_view key) const { return Child(key).AsDouble(); }
  double GetDouble(std::string_view key, double fallback) const;
  int GetInt(std::string_view key) const { return Child(key).AsInt(); }
  int GetInt(std::string_view key, int fallback) const;
  bool GetBool(std::string_view key, bool fallback) const;
  std::string GetString(std::string_view key) const { return Child(key).AsString(); }
  std::string GetString(std::string_view key, const std::string& fallback) const;
  Eigen::Vector3d GetVector3(std::string_view key) const { return Child(key).AsVector3(); }
  Eigen::Vector3d GetVector3(std::string_view key, const Eigen::Vector3d& fallback) const;

  /// A path given in this file, resolved relative to the file's folder.
  std::filesystem::path ResolvePath(const std::string& path) const;

  /// Throws InputError `WHERE: expected EXPECTED[, got 'VALUE']` for this node.
  [[noreturn]] void Fail(std::string_view expected) const;

 private:
  ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string key_path,
             int fallback_line);
  ConfigNode MakeChild(YAML::Node node, std::string key_path) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string key_path_;
  int fallback_line_ = 0;  // the parent's line, for nodes without a mark of their own
  int key_line_ = 0;       // line of the map key that introduced this node, 0 if none
};

/// Reads a pose map: `xyz: [x, y, z]` (m, default zero) and at most one of `rpy: [r, p, y]`
/// (rad), `rpy_deg: [r, p, y]` (degrees) or `quat: [w, x, y, z]` (unit quaternion, to 1e-6).
/// Only those keys are allowed. Throws InputError otherwise.
Eigen::Isometry3d ReadPose(const ConfigNode& node);

}  // namespace dexplan
