// SPDX-License-Identifier: BSD-3-Clause
// numpy and YAML conversions of the Python module, and InputError as a Python exception.
#include <cctype>
#include <cmath>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/errors.h"
#include "core/option_table.h"
#include "python/bindings.h"

namespace dexplan::python {
namespace {

// InputError's message starts `FILE:LINE: KEY: ...`, `FILE: KEY: ...`, `FILE: ...` or
// `KEY: ...` (core/errors.h, ConfigNode::Where). These are its parts, where present.
struct MessageParts {
  std::optional<std::string> file;
  std::optional<int> line;
  std::optional<std::string> key;
};

bool LooksLikePath(std::string_view text) {
  if (text.find('/') != std::string_view::npos) return true;
  for (std::string_view ext : {".yaml", ".yml", ".json", ".csv", ".obj", ".stl", ".ply", ".off",
                               ".urdf", ".html"}) {
    if (text.size() > ext.size() && text.substr(text.size() - ext.size()) == ext) return true;
  }
  return false;
}

bool LooksLikeKey(std::string_view text) {
  if (text.empty()) return false;
  for (char c : text) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' ||
          c == ']' || c == '-')) {
      return false;
    }
  }
  return true;
}

// Messages name sources that are not files in angle brackets (`<string>`, `<options>`) and
// may start with a context of several words (`grasp 6: normals[1]: ...`).
bool IsSyntheticSource(std::string_view text) {
  return text.size() >= 2 && text.front() == '<' && text.back() == '>';
}

MessageParts ParseMessage(std::string_view message) {
  MessageParts parts;
  std::size_t head_end = message.find(": ");
  if (head_end == std::string_view::npos) return parts;
  std::string_view head = message.substr(0, head_end);
  std::string_view rest = message.substr(head_end + 2);
  const std::size_t colon = head.rfind(':');
  const bool has_line = colon != std::string_view::npos && colon + 1 < head.size() &&
                        head.find_first_not_of("0123456789", colon + 1) == std::string_view::npos;
  if (has_line && IsSyntheticSource(head.substr(0, colon))) {
    // A line of generated text (e.g. the YAML of keyword options): neither a file nor a line.
  } else if (has_line) {
    parts.file = std::string(head.substr(0, colon));
    parts.line = std::stoi(std::string(head.substr(colon + 1)));
  } else if (IsSyntheticSource(head) || head.find(' ') != std::string_view::npos) {
    // Not a file; the key may follow.
  } else if (LooksLikePath(head)) {
    parts.file = std::string(head);
  } else if (LooksLikeKey(head)) {
    parts.key = std::string(head);
    return parts;
  } else {
    return parts;
  }
  const std::size_t key_end = rest.find(": ");
  if (key_end != std::string_view::npos && LooksLikeKey(rest.substr(0, key_end))) {
    parts.key = std::string(rest.substr(0, key_end));
  }
  return parts;
}

// The Python type of InputError, set once by BindErrors (the translator cannot capture).
PyObject* g_input_error_type = nullptr;

py::object Optional(const std::optional<std::string>& s) {
  return s ? py::object(py::str(*s)) : py::object(py::none());
}

// The integer an exact-integer Python value stands for (int, numpy integer; not bool, float
// or a float array), via the index protocol; nullopt otherwise.
std::optional<py::int_> AsIndex(py::handle value) {
  if (py::isinstance<py::bool_>(value) || py::isinstance<py::float_>(value)) return std::nullopt;
  PyObject* index = PyNumber_Index(value.ptr());
  if (index == nullptr) {
    PyErr_Clear();
    return std::nullopt;
  }
  return py::reinterpret_steal<py::int_>(index);
}

YAML::Node ToYamlNode(py::handle value_in, const std::string& where) {
  py::object value = py::reinterpret_borrow<py::object>(value_in);
  // numpy: a 0-d array or scalar is its Python value, an array its nested list.
  if (py::hasattr(value, "dtype") && py::hasattr(value, "tolist")) value = value.attr("tolist")();
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  if (const std::optional<py::int_> index = AsIndex(value)) {
    return YAML::Node(py::str(py::handle(*index)).cast<std::string>());
  }
  if (py::isinstance<py::float_>(value)) return YAML::Node(FormatYamlNumber(value.cast<double>()));
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (auto [k, v] : py::reinterpret_borrow<py::dict>(value)) {
      if (!py::isinstance<py::str>(k)) {
        throw py::type_error(fmt::format("{}: option keys must be str, got {}", where,
                                         py::repr(k).cast<std::string>()));
      }
      const std::string key = k.cast<std::string>();
      map[key] = ToYamlNode(v, where.empty() ? key : where + "." + key);
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    int i = 0;
    for (py::handle item : value) seq.push_back(ToYamlNode(item, fmt::format("{}[{}]", where, i++)));
    return seq;
  }
  throw py::type_error(fmt::format("{}: expected a bool, int, float, str, dict or list, got {}",
                                   where, py::str(value.get_type().attr("__name__"))
                                              .cast<std::string>()));
}

py::object FromYamlNode(const YAML::Node& node) {
  if (node.IsMap()) {
    py::dict d;
    for (const auto& kv : node) d[py::str(kv.first.as<std::string>())] = FromYamlNode(kv.second);
    return d;
  }
  if (node.IsSequence()) {
    py::list l;
    for (const auto& item : node) l.append(FromYamlNode(item));
    return l;
  }
  if (node.IsNull()) return py::none();
  const std::string text = node.Scalar();
  if (!text.empty() && text.find_first_not_of("-0123456789") == std::string::npos) {
    return py::int_(py::str(text));
  }
  double x = 0.0;
  if (YAML::convert<double>::decode(node, x)) return py::float_(x);
  bool b = false;
  if (YAML::convert<bool>::decode(node, b)) return py::bool_(b);
  return py::str(text);
}

}  // namespace

py::array_t<double> PoseToArray(const Eigen::Isometry3d& X) {
  py::array_t<double> a({4, 4});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) r(i, j) = X.matrix()(i, j);
  }
  return a;
}

py::array_t<double> VectorToArray(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> a(v.size());
  auto r = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) r(i) = v(i);
  return a;
}

py::dict ContactDict(const SurfacePoint& s) {
  py::dict d;
  d["point"] = VectorToArray(s.p_OS);
  d["normal"] = VectorToArray(s.n_O);
  d["face"] = s.face;
  return d;
}

py::object JsonToPython(const std::string& json) {
  return py::module_::import("json").attr("loads")(json);
}

std::string PythonToYaml(py::handle value, const std::string& where) {
  YAML::Emitter out;
  out << YAML::Flow << ToYamlNode(value, where);
  return out.c_str();
}

py::object YamlToPython(const std::string& yaml) { return FromYamlNode(YAML::Load(yaml)); }

int FingerIndex(const HandModel& hand, py::handle finger) {
  std::string names;
  for (const FingerModel& f : hand.fingers()) names += (names.empty() ? "" : ", ") + f.name;
  if (py::isinstance<py::str>(finger)) {
    const std::string name = finger.cast<std::string>();
    const int index = hand.FindFinger(name);
    if (index < 0) {
      throw py::value_error(
          fmt::format("unknown finger '{}' of hand {} (fingers: {})", name, hand.name(), names));
    }
    return index;
  }
  const std::optional<py::int_> exact = AsIndex(finger);
  if (!exact) throw py::type_error("finger: expected a finger index (int) or name (str)");
  const long index = exact->cast<long>();
  if (index < 0 || index >= hand.num_fingers()) {
    throw py::index_error(fmt::format("finger {} out of range: hand {} has {} fingers ({})",
                                      index, hand.name(), hand.num_fingers(), names));
  }
  return static_cast<int>(index);
}

void BindErrors(py::module_& m) {
  // Never destroyed: the type lives as long as the interpreter, and a static py::object's
  // destructor would run after Python has finalised.
  auto* error = new py::exception<InputError>(m, "InputError", PyExc_ValueError);
  error->attr("__doc__") =
      "Bad input: a file, key or argument dexplan cannot use (a ValueError). `file`, `line` "
      "and `key` hold the parts of the message that name them, or None.";
  error->attr("file") = py::none();
  error->attr("line") = py::none();
  error->attr("key") = py::none();
  g_input_error_type = error->ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::handle type(g_input_error_type);
      py::object instance = py::reinterpret_borrow<py::object>(type)(e.what());
      const MessageParts parts = ParseMessage(e.what());
      instance.attr("file") = Optional(parts.file);
      instance.attr("line") = parts.line ? py::object(py::int_(*parts.line)) : py::none();
      instance.attr("key") = Optional(parts.key);
      PyErr_SetObject(type.ptr(), instance.ptr());
    }
  });
}

}  // namespace dexplan::python
