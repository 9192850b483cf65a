// SPDX-License-Identifier: BSD-3-Clause
#include "core/config_node.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/se3.h"

namespace dexplan {
namespace {

std::string JoinKey(const std::string& parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return fmt::format("{}.{}", parent, key);
}

// The value for a message: a scalar's text, or a list of scalars as `[a, b, c]`; empty for
// anything else. At most 40 characters.
std::string ShortScalar(const YAML::Node& node) {
  std::string text;
  if (node.IsScalar()) {
    text = node.Scalar();
  } else if (node.IsSequence()) {
    text = "[";
    for (std::size_t i = 0; i < node.size() && text.size() <= 40; ++i) {
      if (!node[i].IsScalar()) return {};
      text += (i == 0 ? "" : ", ") + node[i].Scalar();
    }
    text += "]";
  } else {
    return {};
  }
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

const char* KindName(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "a scalar";
}

std::string JoinAllowed(std::span<const std::string_view> keys) {
  std::string out;
  for (std::string_view key : keys) {
    if (!out.empty()) out += ", ";
    out += key;
  }
  return out;
}

}  // namespace

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file,
                       std::string key_path, int fallback_line)
    : node_(std::move(node)),
      file_(std::move(file)),
      key_path_(std::move(key_path)),
      fallback_line_(fallback_line) {}

ConfigNode ConfigNode::MakeChild(YAML::Node node, std::string key_path) const {
  return ConfigNode(std::move(node), file_, std::move(key_path), line());
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& source_name) {
  auto file = std::make_shared<const std::string>(source_name);
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) {
      throw InputError(fmt::format("{}: expected a YAML map, got an empty document",
                                   source_name));
    }
    return ConfigNode(root, file, "", 1);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    throw InputError(fmt::format("{}:{}: invalid YAML: {}", source_name, line, e.msg));
  }
}

ConfigNode ConfigNode::LoadFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in || std::filesystem::is_directory(file)) {
    throw InputError(fmt::format("{}: cannot open file", file.string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return LoadString(text.str(), file.string());
}

int ConfigNode::line() const {
  const YAML::Mark mark = node_.Mark();
  if (mark.is_null() || mark.line < 0) return fallback_line_;
  return mark.line + 1;
}

std::string ConfigNode::WhereKey() const {
  if (key_line_ <= 0) return Where();
  const std::string key = key_path_.empty() ? std::string("(top level)") : key_path_;
  return fmt::format("{}:{}: {}", *file_, key_line_, key);
}

std::string ConfigNode::Where() const {
  // A block map or list starts on the line after its key: name the key's line.
  if (key_line_ > 0 && !node_.IsScalar()) return WhereKey();
  const std::string key = key_path_.empty() ? std::string("(top level)") : key_path_;
  const int l = line();
  if (l > 0) return fmt::format("{}:{}: {}", *file_, l, key);
  return fmt::format("{}: {}", *file_, key);
}

void ConfigNode::Fail(std::string_view expected) const {
  const std::string got = ShortScalar(node_);
  if (!got.empty()) {
    throw InputError(fmt::format("{}: expected {}, got '{}'", Where(), expected, got));
  }
  throw InputError(fmt::format("{}: expected {}, got {}", Where(), expected, KindName(node_)));
}

bool ConfigNode::Has(std::string_view key) const {
  return node_.IsMap() && node_[std::string(key)].IsDefined();
}

std::optional<ConfigNode> ConfigNode::Find(std::string_view key) const {
  if (!node_.IsMap()) Fail("a map");
  YAML::Node child = node_[std::string(key)];
  if (!child.IsDefined()) return std::nullopt;
  ConfigNode out = MakeChild(child, JoinKey(key_path_, key));
  // The key's own line: yaml-cpp keeps marks on key nodes, found by iterating the map.
  for (const auto& entry : node_) {
    if (entry.first.IsScalar() && entry.first.Scalar() == key) {
      const YAML::Mark mark = entry.first.Mark();
      if (!mark.is_null() && mark.line >= 0) out.key_line_ = mark.line + 1;
      break;
    }
  }
  return out;
}

ConfigNode ConfigNode::Child(std::string_view key) const {
  std::optional<ConfigNode> child = Find(key);
  if (!child) {
    throw InputError(fmt::format("{}: missing required key '{}'",
                                 ConfigNode(node_, file_, JoinKey(key_path_, key), line())
                                     .Where(),
                                 key));
  }
  return *child;
}

std::vector<ConfigNode> ConfigNode::Elements() const {
  if (!node_.IsSequence()) Fail("a list");
  std::vector<ConfigNode> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.push_back(MakeChild(node_[i], fmt::format("{}[{}]", key_path_, i)));
  }
  return out;
}

std::vector<std::pair<std::string, ConfigNode>> ConfigNode::Entries() const {
  if (!node_.IsMap()) Fail("a map");
  std::vector<std::pair<std::string, ConfigNode>> out;
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    ConfigNode key_node = MakeChild(entry.first, key_path_);
    if (!entry.first.IsScalar()) key_node.Fail("a plain key");
    const std::string key = entry.first.Scalar();
    ConfigNode value = MakeChild(entry.second, JoinKey(key_path_, key));
    value.key_line_ = key_node.line();
    if (!seen.insert(key).second) {
      throw InputError(fmt::format("{}: duplicate key", value.WhereKey()));
    }
    out.emplace_back(key, value);
  }
  return out;
}

void ConfigNode::ExpectKeys(std::initializer_list<std::string_view> allowed) const {
  ExpectKeys(std::span<const std::string_view>(allowed.begin(), allowed.size()));
}

void ConfigNode::ExpectKeys(std::span<const std::string_view> allowed) const {
  for (const auto& [key, value] : Entries()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || a == key;
    if (!known) {
      throw InputError(fmt::format("{}: unknown key '{}' (allowed here: {})", value.WhereKey(),
                                   key, JoinAllowed(allowed)));
    }
  }
}

std::string ConfigNode::ExpectOneOf(std::initializer_list<std::string_view> keys) const {
  std::string found;
  for (std::string_view key : keys) {
    if (!Has(key)) continue;
    if (!found.empty()) {
      throw InputError(fmt::format("{}: keys '{}' and '{}' exclude each other",
                                   Child(key).WhereKey(), found, key));
    }
    found = key;
  }
  if (found.empty()) {
    throw InputError(
        fmt::format("{}: expected one of the keys: {}", Where(),
                    JoinAllowed(std::span<const std::string_view>(keys.begin(), keys.size()))));
  }
  return found;
}

double ConfigNode::AsDouble() const {
  if (!node_.IsScalar()) Fail("a finite number");
  double value = 0.0;
  try {
    value = node_.as<double>();
  } catch (const YAML::Exception&) {
    Fail("a finite number");
  }
  if (!std::isfinite(value)) Fail("a finite number");
  return value;
}

double ConfigNode::AsDoubleOrInfinity() const {
  constexpr std::string_view kExpected = "a number (or .inf)";
  if (!node_.IsScalar()) Fail(kExpected);
  double value = 0.0;
  try {
    value = node_.as<double>();
  } catch (const YAML::Exception&) {
    Fail(kExpected);
  }
  if (std::isnan(value)) Fail(kExpected);
  return value;
}

int ConfigNode::AsInt() const {
  if (!node_.IsScalar()) Fail("an integer");
  try {
    return node_.as<int>();
  } catch (const YAML::Exception&) {
    Fail("an integer");
  }
}

bool ConfigNode::AsBool() const {
  if (!node_.IsScalar()) Fail("true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    Fail("true or false");
  }
}

std::string ConfigNode::AsString() const {
  if (!node_.IsScalar()) Fail("a string");
  return node_.Scalar();
}

Eigen::VectorXd ConfigNode::AsVector(int size) const {
  const std::string expected = fmt::format("a list of {} finite numbers", size);
  if (!node_.IsSequence() || static_cast<int>(node_.size()) != size) Fail(expected);
  Eigen::VectorXd out(size);
  const std::vector<ConfigNode> elements = Elements();
  for (int i = 0; i < size; ++i) out[i] = elements[i].AsDouble();
  return out;
}

Eigen::Vector3d ConfigNode::AsVector3() const { return AsVector(3); }

double ConfigNode::GetDouble(std::string_view key, double fallback) const {
  const auto child = Find(key);
  return child ? child->AsDouble() : fallback;
}

int ConfigNode::GetInt(std::string_view key, int fallback) const {
  const auto child = Find(key);
  return child ? child->AsInt() : fallback;
}

bool ConfigNode::GetBool(std::string_view key, bool fallback) const {
  const auto child = Find(key);
  return child ? child->AsBool() : fallback;
}

std::string ConfigNode::GetString(std::string_view key, const std::string& fallback) const {
  const auto child = Find(key);
  return child ? child->AsString() : fallback;
}

Eigen::Vector3d ConfigNode::GetVector3(std::string_view key,
                                       const Eigen::Vector3d& fallback) const {
  const auto child = Find(key);
  return child ? child->AsVector3() : fallback;
}

std::filesystem::path ConfigNode::ResolvePath(const std::string& path) const {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return p;
  // lexically_normal: messages name `hands/h.yaml`, not `problems/../hands/h.yaml`.
  return (std::filesystem::path(*file_).parent_path() / p).lexically_normal();
}

Eigen::Isometry3d ReadPose(const ConfigNode& node) {
  node.ExpectKeys({"xyz", "rpy", "rpy_deg", "quat"});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = node.GetVector3("xyz", Eigen::Vector3d::Zero());
  int rotations = 0;
  if (const auto rpy = node.Find("rpy")) {
    X.linear() = RotationFromRpy(rpy->AsVector3());
    ++rotations;
  }
  if (const auto rpy_deg = node.Find("rpy_deg")) {
    X.linear() = RotationFromRpy(rpy_deg->AsVector3() * (std::numbers::pi / 180.0));
    ++rotations;
  }
  if (const auto quat = node.Find("quat")) {
    const Eigen::VectorXd wxyz = quat->AsVector(4);
    if (std::abs(wxyz.norm() - 1.0) > 1e-6) quat->Fail("a unit quaternion [w, x, y, z]");
    X.linear() = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).toRotationMatrix();
    ++rotations;
  }
  if (rotations > 1) node.Fail("at most one of rpy, rpy_deg, quat");
  return X;
}

}  // namespace dexplan
