// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <bit>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/checks.h"
#include "core/config_node.h"
#include "core/errors.h"

namespace dexplan {

/// A number as YAML that reads back to the same double: the shortest decimal that
/// round-trips (with ".0" when integral, so that it reads as a float), `.inf`, `-.inf` or
/// `.nan`.
std::string FormatYamlNumber(double value);

/// The one description of an options struct's fields: for each, its YAML key, the member it
/// maps to and the values it accepts (a NumberRange, the names of an enum, or the table of
/// a nested options struct), plus rules between fields. From it come reading from YAML
/// (ConfigNode), writing YAML, validation with the full key path in every message, and
/// comparison of two structs field by field. Build one per struct next to the struct and
/// keep it in a function-local static; the struct's Validate(where) calls Validate(). A
/// field left out of the table can be neither read, written, checked nor compared: list
/// every field of the struct, in declaration order.
///
/// Messages: a field out of range gives `WHERE.KEY: expected WHAT, got VALUE` from Validate()
/// and `FILE:LINE: KEY.PATH: expected WHAT, got 'VALUE'` from Read().
template <typename Options>
class OptionTable {
 public:
  /// A rule between fields: throws InputError naming JoinKeyPath(where, field) if violated;
  /// `where` is the struct's key path.
  using Rule = std::function<void(const Options& options, const std::string& where)>;

  /// A double field; a value that reads as infinity is accepted only if `range` holds it.
  OptionTable& Number(std::string key, double Options::*member, NumberRange range) {
    return AddNumber(std::move(key), member, std::move(range));
  }

  /// An int field.
  OptionTable& Integer(std::string key, int Options::*member, NumberRange range) {
    return AddNumber(std::move(key), member, std::move(range));
  }

  /// A bool field (`true` / `false`).
  OptionTable& Flag(std::string key, bool Options::*member) {
    Field field;
    field.key = std::move(key);
    field.read = [member](const ConfigNode& node, Options* o) { o->*member = node.AsBool(); };
    field.validate = [](const Options&, const std::string&) {};
    field.write = [member](const Options& o, const std::string&, std::string* out) {
      *out += o.*member ? "true" : "false";
    };
    field.equal = [member](const Options& a, const Options& b) { return a.*member == b.*member; };
    fields_.push_back(std::move(field));
    return *this;
  }

  /// An enum field, written by name; `names` lists every value (in the order messages list
  /// them).
  template <typename Enum>
  OptionTable& Choice(std::string key, Enum Options::*member,
                      std::vector<std::pair<std::string, Enum>> names) {
    Field field;
    field.key = std::move(key);
    field.read = [member, names](const ConfigNode& node, Options* o) {
      const std::string name = node.AsString();
      std::string allowed;
      for (const auto& [n, v] : names) {
        if (n == name) {
          o->*member = v;
          return;
        }
        allowed += (allowed.empty() ? "" : ", ") + n;
      }
      node.Fail("one of " + allowed);
    };
    field.validate = [member, names, key = field.key](const Options& o,
                                                      const std::string& where) {
      for (const auto& [n, v] : names) {
        if (v == o.*member) return;
      }
      throw InputError(JoinKeyPath(where, key) + ": expected a named value, got " +
                       std::to_string(static_cast<long long>(o.*member)));
    };
    field.write = [member, names](const Options& o, const std::string&, std::string* out) {
      for (const auto& [n, v] : names) {
        if (v == o.*member) {
          *out += n;
          return;
        }
      }
      DEXPLAN_DEMAND(false);  // Validate() rejects unnamed values
    };
    field.equal = [member](const Options& a, const Options& b) { return a.*member == b.*member; };
    fields_.push_back(std::move(field));
    return *this;
  }

  /// A nested options struct with its own table (which must outlive this one), written as
  /// a mapping; `key: null` or `key: {}` keeps it.
  template <typename Nested>
  OptionTable& Struct(std::string key, Nested Options::*member, const OptionTable<Nested>& table) {
    const OptionTable<Nested>* nested = &table;
    Field field;
    field.key = std::move(key);
    field.nested = true;
    field.read = [member, nested](const ConfigNode& node, Options* o) {
      if (node.IsNull()) return;
      if (!node.IsMap()) node.Fail("a mapping of options");
      nested->Read(node, &(o->*member));
    };
    field.validate = [member, nested, key = field.key](const Options& o,
                                                       const std::string& where) {
      nested->Validate(o.*member, JoinKeyPath(where, key));
    };
    field.write = [member, nested](const Options& o, const std::string& indent,
                                   std::string* out) {
      nested->Write(o.*member, indent, out);
    };
    field.differ = [member, nested](const Options& a, const Options& b,
                                    const std::string& where) {
      return nested->FirstDifference(a.*member, b.*member, where);
    };
    field.paths = [nested](const std::string& where) { return nested->KeyPaths(where); };
    fields_.push_back(std::move(field));
    return *this;
  }

  /// A rule between fields, checked by Validate() after every field.
  OptionTable& Check(Rule rule) {
    rules_.push_back(std::move(rule));
    return *this;
  }

  /// Reads the keys present in the map `node` into `options`; absent keys keep their value.
  /// Throws InputError naming the file, line and key for an unknown key, a value of the
  /// wrong type, or out of its range. Does not check the rules (call Validate()).
  void Read(const ConfigNode& node, Options* options) const {
    std::vector<std::string_view> keys;
    keys.reserve(fields_.size());
    for (const Field& field : fields_) keys.push_back(field.key);
    node.ExpectKeys(keys);
    for (const Field& field : fields_) {
      if (const auto child = node.Find(field.key)) field.read(*child, options);
    }
  }

  /// Throws InputError `WHERE.KEY.PATH: expected ...` for the first field out of range or
  /// rule violated (nested structs checked in place, their rules included).
  void Validate(const Options& options, const std::string& where) const {
    for (const Field& field : fields_) field.validate(options, where);
    for (const Rule& rule : rules_) rule(options, where);
  }

  /// Appends every field as block YAML (`key: value` lines, nested structs as indented
  /// mappings), each line starting with `indent`, in table order. Reads back with Read() to
  /// the same values.
  void Write(const Options& options, const std::string& indent, std::string* out) const {
    for (const Field& field : fields_) {
      *out += indent + field.key + ":";
      if (field.nested) {
        *out += "\n";
        field.write(options, indent + "  ", out);
      } else {
        *out += " ";
        field.write(options, indent, out);
        *out += "\n";
      }
    }
  }

  /// Key path (under `where`) of the first field in which `a` and `b` differ (doubles
  /// compared bit for bit); empty if none does.
  std::string FirstDifference(const Options& a, const Options& b,
                              const std::string& where = "") const {
    for (const Field& field : fields_) {
      const std::string path = JoinKeyPath(where, field.key);
      if (field.nested) {
        std::string inner = field.differ(a, b, path);
        if (!inner.empty()) return inner;
      } else if (!field.equal(a, b)) {
        return path;
      }
    }
    return {};
  }

  /// Key paths of every leaf field under `where`, in table order.
  std::vector<std::string> KeyPaths(const std::string& where = "") const {
    std::vector<std::string> out;
    for (const Field& field : fields_) {
      const std::string path = JoinKeyPath(where, field.key);
      if (!field.nested) {
        out.push_back(path);
        continue;
      }
      for (std::string& p : field.paths(path)) out.push_back(std::move(p));
    }
    return out;
  }

 private:
  // A double or int field.
  template <typename Value>
  OptionTable& AddNumber(std::string key, Value Options::*member, NumberRange range) {
    Field field;
    field.key = std::move(key);
    field.read = [member, range](const ConfigNode& node, Options* o) {
      Value value;
      if constexpr (std::is_same_v<Value, double>) {
        value = range.AcceptsInfinity() ? node.AsDoubleOrInfinity() : node.AsDouble();
      } else {
        value = node.AsInt();
      }
      if (!range.Contains(value)) node.Fail(range.expected);
      o->*member = value;
    };
    field.validate = [member, range, key = field.key](const Options& o,
                                                      const std::string& where) {
      if (!range.Contains(o.*member)) Require(o.*member, range, JoinKeyPath(where, key));
    };
    field.write = [member](const Options& o, const std::string&, std::string* out) {
      if constexpr (std::is_same_v<Value, double>) {
        *out += FormatYamlNumber(o.*member);
      } else {
        *out += std::to_string(o.*member);
      }
    };
    field.equal = [member](const Options& a, const Options& b) {
      if constexpr (std::is_same_v<Value, double>) {  // bit for bit: -0 and NaN too
        return std::bit_cast<std::uint64_t>(a.*member) == std::bit_cast<std::uint64_t>(b.*member);
      } else {
        return a.*member == b.*member;
      }
    };
    fields_.push_back(std::move(field));
    return *this;
  }

  struct Field {
    std::string key;
    bool nested = false;
    std::function<void(const ConfigNode&, Options*)> read;
    std::function<void(const Options&, const std::string&)> validate;
    std::function<void(const Options&, const std::string&, std::string*)> write;
    std::function<bool(const Options&, const Options&)> equal;
    std::function<std::string(const Options&, const Options&, const std::string&)> differ;
    std::function<std::vector<std::string>(const std::string&)> paths;
  };

  std::vector<Field> fields_;
  std::vector<Rule> rules_;
};

}  // namespace dexplan
