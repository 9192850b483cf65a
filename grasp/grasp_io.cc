// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/grasp_io.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/config_node.h"
#include "core/errors.h"
#include "core/object_model.h"

namespace dexplan {
namespace {

constexpr double kUnitNormalTolerance = 1e-3;

Eigen::Vector3d CheckedNormal(const Eigen::Vector3d& n, const std::string& where) {
  const double norm = n.norm();
  if (!(norm > 0.0)) throw InputError(where + ": expected a unit vector, got a zero vector");
  if (std::abs(norm - 1.0) > kUnitNormalTolerance) {
    throw InputError(fmt::format("{}: expected a unit vector (length 1 to within {:g}), got "
                                 "length {:.6g}",
                                 where, kUnitNormalTolerance, norm));
  }
  return n / norm;
}

}  // namespace

GraspSpec MakeGraspSpec(const GraspInput& raw, NormalSource source, const GraspKeyWhere& where) {
  GraspSpec spec;
  if (raw.points.empty()) throw InputError(where("points") + ": expected at least one contact");
  if (source == NormalSource::kFile && !raw.normals) {
    throw InputError(where("normals") + ": missing (k x 3 unit vectors pointing into the object)");
  }
  if (source == NormalSource::kObject && raw.normals) {
    throw InputError(where("normals") +
                     ": not allowed with an object (normals are taken from its mesh)");
  }
  if (raw.normals && raw.normals->size() != raw.points.size()) {
    throw InputError(fmt::format("{}: expected {} rows (one per point), got {}",
                                 where("normals"), raw.points.size(), raw.normals->size()));
  }
  for (std::size_t i = 0; i < raw.points.size(); ++i) {
    PointContact c;
    c.p_OC = raw.points[i];
    if (raw.normals) {
      c.n_O = CheckedNormal((*raw.normals)[i], fmt::format("{}[{}]", where("normals"), i));
    }
    spec.contacts.push_back(c);
  }
  if (raw.model) spec.model.type = ParseContactModelName(*raw.model, where("model"));
  if (raw.mu) {
    if (*raw.mu < 0.0) {
      throw InputError(fmt::format("{}: expected a number >= 0, got {}", where("mu"), *raw.mu));
    }
    spec.model.mu = *raw.mu;
  }
  if (raw.edges) {
    if (*raw.edges < 3) {
      throw InputError(
          fmt::format("{}: expected an integer >= 3, got {}", where("edges"), *raw.edges));
    }
    spec.model.cone_edges = *raw.edges;
  }
  if (raw.gamma) {
    if (spec.model.type != ContactType::kSoftFinger) {
      throw InputError(where("gamma") + ": only used with model: sfc");
    }
    if (*raw.gamma < 0.0) {
      throw InputError(
          fmt::format("{}: expected a number >= 0 (m), got {}", where("gamma"), *raw.gamma));
    }
    spec.model.torsional_friction = *raw.gamma;
  }
  if (raw.rho) {
    if (!(*raw.rho > 0.0)) {
      throw InputError(
          fmt::format("{}: expected a number > 0 (m), got {}", where("rho"), *raw.rho));
    }
    spec.rho = raw.rho;
  }
  spec.center = raw.center;
  return spec;
}

namespace {

// ---- YAML ----

GraspSpec LoadYaml(const std::filesystem::path& file, NormalSource source) {
  const ConfigNode root = ConfigNode::LoadFile(file);
  if (!root.IsMap()) root.Fail("a map with points, normals, ...");
  root.ExpectKeys({"points", "normals", "mu", "edges", "rho", "center", "model", "gamma"});
  GraspInput raw;
  auto read_rows = [](const ConfigNode& node) {
    std::vector<Eigen::Vector3d> rows;
    for (const ConfigNode& row : node.Elements()) rows.push_back(row.AsVector3());
    return rows;
  };
  raw.points = read_rows(root.Child("points"));
  if (auto n = root.Find("normals")) raw.normals = read_rows(*n);
  if (auto v = root.Find("mu")) raw.mu = v->AsDouble();
  if (auto v = root.Find("edges")) raw.edges = v->AsInt();
  if (auto v = root.Find("gamma")) raw.gamma = v->AsDouble();
  if (auto v = root.Find("rho")) raw.rho = v->AsDouble();
  if (auto v = root.Find("center")) raw.center = v->AsVector3();
  if (auto v = root.Find("model")) raw.model = v->AsString();
  return MakeGraspSpec(raw, source, [&](const std::string& key) {
    if (auto node = root.Find(key)) return node->WhereKey();
    return root.file() + ": " + key;
  });
}

// ---- JSON ----

double JsonNumber(const nlohmann::json& value, const std::string& where) {
  if (!value.is_number()) {
    throw InputError(fmt::format("{}: expected a number, got {}", where, value.dump()));
  }
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw InputError(where + ": expected a finite number");
  return x;
}

Eigen::Vector3d JsonVector3(const nlohmann::json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3) {
    throw InputError(fmt::format("{}: expected a list of 3 finite numbers, got {}", where,
                                 value.dump()));
  }
  return {JsonNumber(value[0], where), JsonNumber(value[1], where), JsonNumber(value[2], where)};
}

std::vector<Eigen::Vector3d> JsonRows(const nlohmann::json& value, const std::string& where) {
  if (!value.is_array()) {
    throw InputError(fmt::format("{}: expected a list of [x, y, z] rows", where));
  }
  std::vector<Eigen::Vector3d> rows;
  for (std::size_t i = 0; i < value.size(); ++i) {
    rows.push_back(JsonVector3(value[i], fmt::format("{}[{}]", where, i)));
  }
  return rows;
}

GraspSpec LoadJson(const std::filesystem::path& file, NormalSource source) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open file");
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(fmt::format("{}: invalid JSON at byte {}: {}", file.string(), e.byte,
                                 e.what()));
  } catch (const nlohmann::json::exception& e) {
    // out_of_range: a number beyond double range (1e999).
    throw InputError(fmt::format("{}: invalid JSON: {}", file.string(), e.what()));
  }
  const std::string name = file.string();
  auto where = [&](const std::string& key) { return name + ": " + key; };
  if (!root.is_object()) throw InputError(name + ": expected a JSON object with points, ...");
  static const char* const kAllowed[] = {"points", "normals", "mu",    "edges",
                                         "rho",    "center",  "model", "gamma"};
  for (const auto& [key, value] : root.items()) {
    bool known = false;
    for (const char* k : kAllowed) known = known || key == k;
    if (!known) {
      throw InputError(fmt::format("{}: unknown key '{}' (allowed here: points, normals, mu, "
                                   "edges, rho, center, model, gamma)",
                                   where(key), key));
    }
  }
  GraspInput raw;
  if (!root.contains("points")) throw InputError(where("points") + ": missing");
  raw.points = JsonRows(root["points"], where("points"));
  if (root.contains("normals")) raw.normals = JsonRows(root["normals"], where("normals"));
  if (root.contains("mu")) raw.mu = JsonNumber(root["mu"], where("mu"));
  if (root.contains("edges")) {
    const nlohmann::json& e = root["edges"];
    if (!e.is_number_integer()) {
      throw InputError(fmt::format("{}: expected an integer, got {}", where("edges"), e.dump()));
    }
    raw.edges = e.get<int>();
  }
  if (root.contains("gamma")) raw.gamma = JsonNumber(root["gamma"], where("gamma"));
  if (root.contains("rho")) raw.rho = JsonNumber(root["rho"], where("rho"));
  if (root.contains("center")) raw.center = JsonVector3(root["center"], where("center"));
  if (root.contains("model")) {
    if (!root["model"].is_string()) {
      throw InputError(fmt::format("{}: expected pcwf, sfc or frictionless, got {}",
                                   where("model"), root["model"].dump()));
    }
    raw.model = root["model"].get<std::string>();
  }
  return MakeGraspSpec(raw, source, where);
}

// ---- CSV ----

std::vector<std::string_view> SplitCommas(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? line.npos
                                                                        : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  for (std::string_view& f : fields) {
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) {
      f.remove_suffix(1);
    }
  }
  return fields;
}

const char* const kFixedColumns[] = {"id", "model", "mu", "edges", "gamma",
                                     "rho", "cx",  "cy", "cz"};
constexpr int kNumFixedColumns = 9;
const char* const kGroupColumns[] = {"p{}x", "p{}y", "p{}z", "n{}x", "n{}y", "n{}z"};

std::string ColumnName(int column) {
  if (column < kNumFixedColumns) return kFixedColumns[column];
  const int group = (column - kNumFixedColumns) / 6;
  return fmt::format(fmt::runtime(kGroupColumns[(column - kNumFixedColumns) % 6]), group + 1);
}

double ParseNumber(std::string_view text, const std::string& where) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
    throw InputError(fmt::format("{}: expected a finite number, got '{}'", where, text));
  }
  return value;
}

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

}  // namespace

ContactType ParseContactModelName(std::string_view name, const std::string& where) {
  if (name == "pcwf") return ContactType::kPointWithFriction;
  if (name == "sfc") return ContactType::kSoftFinger;
  if (name == "frictionless") return ContactType::kFrictionless;
  throw InputError(fmt::format("{}: expected pcwf, sfc or frictionless, got '{}'", where, name));
}

std::string_view ContactModelName(ContactType type) {
  switch (type) {
    case ContactType::kPointWithFriction:
      return "pcwf";
    case ContactType::kSoftFinger:
      return "sfc";
    case ContactType::kFrictionless:
      return "frictionless";
  }
  return "unknown";
}

GraspSpec LoadContactsFile(const std::filesystem::path& file, NormalSource normals) {
  if (file.extension() == ".json") return LoadJson(file, normals);
  return LoadYaml(file, normals);
}

void AttachToObject(const ObjectModel& object, double tolerance, const std::string& where,
                    GraspSpec* spec) {
  for (std::size_t i = 0; i < spec->contacts.size(); ++i) {
    PointContact& c = spec->contacts[i];
    const ClosestPoint closest = object.FindClosestPoint(c.p_OC);
    if (closest.distance > tolerance) {
      throw InputError(fmt::format(
          "{}: points[{}]: contact {} is {:.3g} m from the surface of {} (tolerance {:g} m)",
          where, i, i, closest.distance, object.name(), tolerance));
    }
    c.p_OC = closest.point.p_OS;
    c.n_O = -closest.point.n_O;
  }
}

WrenchScale ResolveWrenchScale(const GraspSpec& spec, const ObjectModel* object,
                               const std::string& where) {
  WrenchScale scale;
  if (object != nullptr) scale = WrenchScale::FromObject(*object);
  if (spec.center) scale.p_OR = *spec.center;
  if (spec.rho) {
    scale.rho = *spec.rho;
  } else if (object == nullptr) {
    double largest = 0.0;
    for (const PointContact& c : spec.contacts) {
      largest = std::max(largest, (c.p_OC - scale.p_OR).norm());
    }
    if (!(largest > 0.0)) {
      throw InputError(where + ": rho: every contact is at the center; give rho (m)");
    }
    scale.rho = largest;
  }
  scale.Validate(where);
  return scale;
}

std::string GraspCsvHeader(int max_contacts) {
  std::string header;
  for (int c = 0; c < kNumFixedColumns + 6 * max_contacts; ++c) {
    if (c > 0) header += ',';
    header += ColumnName(c);
  }
  return header;
}

int ParseGraspCsvHeader(std::string_view line, const std::string& file) {
  const std::vector<std::string_view> fields = SplitCommas(line);
  const int groups = (static_cast<int>(fields.size()) - kNumFixedColumns) / 6;
  const bool shape_ok = groups >= 1 &&
                        static_cast<int>(fields.size()) == kNumFixedColumns + 6 * groups;
  for (int c = 0; shape_ok && c < static_cast<int>(fields.size()); ++c) {
    if (fields[c] != ColumnName(c)) {
      throw InputError(fmt::format("{}:1: column {}: expected header '{}', got '{}'", file,
                                   c + 1, ColumnName(c), fields[c]));
    }
  }
  if (!shape_ok) {
    throw InputError(fmt::format("{}:1: expected the header {} (with 1 or more contact "
                                 "groups), got {} columns",
                                 file, GraspCsvHeader(1) + ",...", fields.size()));
  }
  return groups;
}

GraspCsvRow ParseGraspCsvRow(std::string_view line, int line_number, int max_contacts,
                             const std::string& file) {
  std::vector<std::string_view> fields = SplitCommas(line);
  auto where = [&](int column) {
    return fmt::format("{}:{}: {}", file, line_number, ColumnName(column));
  };
  while (static_cast<int>(fields.size()) > kNumFixedColumns && fields.back().empty()) {
    fields.pop_back();
  }
  const int num_fields = static_cast<int>(fields.size());
  const int groups = (num_fields - kNumFixedColumns) / 6;
  if (num_fields < kNumFixedColumns + 6 || (num_fields - kNumFixedColumns) % 6 != 0 ||
      groups > max_contacts) {
    throw InputError(fmt::format("{}:{}: expected {} fixed fields and 1 to {} groups of 6 "
                                 "contact numbers, got {} non-empty-trailing fields",
                                 file, line_number, kNumFixedColumns, max_contacts, num_fields));
  }
  GraspCsvRow row;
  row.line = line_number;
  row.id = std::string(fields[0]);
  GraspInput raw;
  raw.model = std::string(fields[1]);
  raw.mu = ParseNumber(fields[2], where(2));
  const double edges = ParseNumber(fields[3], where(3));
  if (edges != std::floor(edges) || std::abs(edges) > 1e6) {
    throw InputError(fmt::format("{}: expected an integer, got '{}'", where(3), fields[3]));
  }
  raw.edges = static_cast<int>(edges);
  if (!fields[4].empty()) raw.gamma = ParseNumber(fields[4], where(4));
  if (!fields[5].empty()) raw.rho = ParseNumber(fields[5], where(5));
  raw.center = Eigen::Vector3d(ParseNumber(fields[6], where(6)), ParseNumber(fields[7], where(7)),
                               ParseNumber(fields[8], where(8)));
  std::vector<Eigen::Vector3d> normals;
  for (int g = 0; g < groups; ++g) {
    const int c0 = kNumFixedColumns + 6 * g;
    Eigen::Vector3d p, n;
    for (int k = 0; k < 3; ++k) {
      p(k) = ParseNumber(fields[c0 + k], where(c0 + k));
      n(k) = ParseNumber(fields[c0 + 3 + k], where(c0 + 3 + k));
    }
    raw.points.push_back(p);
    // Name the group's first normal column in normal errors.
    normals.push_back(n);
  }
  // gamma given as 0 with pcwf is harmless in a table with a gamma column.
  if (raw.gamma && *raw.gamma == 0.0 && *raw.model != "sfc") raw.gamma.reset();
  // Check normals here to name their columns; MakeGraspSpec then sees valid ones.
  for (int g = 0; g < groups; ++g) {
    normals[g] = CheckedNormal(normals[g], where(kNumFixedColumns + 6 * g + 3) + ".." +
                                               ColumnName(kNumFixedColumns + 6 * g + 5));
  }
  raw.normals = normals;
  row.spec = MakeGraspSpec(raw, NormalSource::kFile, [&](const std::string& key) {
    static const std::pair<const char*, int> kColumns[] = {
        {"model", 1}, {"mu", 2}, {"edges", 3}, {"gamma", 4}, {"rho", 5}};
    for (const auto& [name, column] : kColumns) {
      if (key == name) return where(column);
    }
    return fmt::format("{}:{}: {}", file, line_number, key);
  });
  return row;
}

std::string GraspCsvRowId(std::string_view line) {
  const std::size_t comma = line.find(',');
  return std::string(SplitCommas(line.substr(0, comma))[0]);
}

std::string QualityCsvHeader() {
  return "row,id,status,force_closure,rank,d_star,eps_l1,eps_linf,volume,rho,message";
}

std::string QualityCsvLine(int line, const std::string& id, const QualityResult& q) {
  const std::string status =
      q.status == SolverStatus::kSuccess ? "ok" : std::string(ToString(q.status));
  return fmt::format("{},{},{},{},{},{:.9g},{:.9g},{},{:.9g},{:.9g},{}", line, id, status,
                     q.force_closure ? 1 : 0, q.rank, q.d_star, q.eps_l1,
                     q.eps_linf_computed || !q.force_closure ? fmt::format("{:.9g}", q.eps_linf)
                                                             : std::string(),
                     q.volume, q.rho, Quoted(q.message));
}

std::string QualityCsvErrorLine(int line, const std::string& id, const std::string& message) {
  return fmt::format("{},{},error,,,,,,,,{}", line, id, Quoted(message));
}

}  // namespace dexplan
