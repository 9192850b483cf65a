// SPDX-License-Identifier: BSD-3-Clause
#include "bench/run_record.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bench/io_internal.h"
#include "core/errors.h"

namespace dexplan {
namespace {

std::string Quote(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// Splits one CSV line (no embedded newlines: messages are written on one line).
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

// The JSON line's fields besides `stats`, which PlanStatisticsToJson() writes.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RunRecord, experiment, problem, planner, run, seed, status,
                                   valid, time_s, params, time_limit_s, memory_limit_mb,
                                   max_rss_mb, host, start_time, message, optimise_time_s)

// A whole field as a double; InputError naming `where` otherwise.
double ParseNumber(const std::string& text, const std::string& where) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument("trailing");
    return v;
  } catch (const std::exception&) {
    throw InputError(fmt::format("{}: expected a number, got '{}'", where, text));
  }
}

// The cost history as one field: `time:cost` points joined by `;` (no commas, so no quotes).
std::string CostHistoryField(const std::vector<CostPoint>& history) {
  std::string out;
  for (const CostPoint& p : history) {
    out += fmt::format("{}{}:{}", out.empty() ? "" : ";", p.time, p.cost);
  }
  return out;
}

std::vector<CostPoint> ParseCostHistory(const std::string& text, const std::string& where) {
  std::vector<CostPoint> history;
  if (text.empty()) return history;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    const std::string point = text.substr(start, end - start);
    const std::size_t colon = point.find(':');
    if (colon == std::string::npos) {
      throw InputError(fmt::format("{}: expected TIME:COST points joined by ';', got '{}'", where,
                                   point));
    }
    history.push_back({ParseNumber(point.substr(0, colon), where),
                       ParseNumber(point.substr(colon + 1), where)});
    if (end == text.size()) return history;
    start = end + 1;
  }
}

// The columns an older runs.csv may lack (added later; its other columns in the same order).
bool AddedLater(const std::string& column) {
  static const std::vector<std::string> kAddedLater = {
      "valid", "rotation_rad", "start_goal_angle_rad", "short_transfers",
      "regrasps_lower_bound", "min_eps_l1", "min_friction", "max_approach_angle_rad",
      "first_cost", "first_cost_time_s", "final_cost", "final_cost_time_s", "optimise_rounds",
      "cost_history", "optimise_time_s"};
  return std::find(kAddedLater.begin(), kAddedLater.end(), column) != kAddedLater.end();
}

std::string OneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

}  // namespace

const std::vector<std::string>& RunCsvColumns() {
  static const std::vector<std::string> kColumns = {
      "experiment", "problem", "planner", "run", "seed", "status", "time_s", "nodes", "edges",
      "components", "regrasps", "regrasps_before_min", "ik_solves", "fc_tests",
      "collision_checks", "path_length", "valid", "params", "samples", "time_graph_s",
      "time_search_s", "rotation_rad", "start_goal_angle_rad", "short_transfers",
      "regrasps_lower_bound", "min_eps_l1", "min_friction", "max_approach_angle_rad",
      "first_cost", "first_cost_time_s", "final_cost", "final_cost_time_s", "optimise_rounds",
      "cost_history", "time_limit_s", "optimise_time_s", "memory_limit_mb", "max_rss_mb",
      "host", "start_time", "message"};
  return kColumns;
}

std::string RunCsvHeader() {
  std::string out;
  for (const std::string& c : RunCsvColumns()) out += (out.empty() ? "" : ",") + c;
  return out + "\n";
}

std::string ToCsvRow(const RunRecord& r) {
  // The statistics columns are empty when the run reported no statistics.
  const PlanStatistics s = r.stats.value_or(PlanStatistics());
  auto stat = [&](auto value) { return r.stats ? fmt::format("{}", value) : std::string(); };
  auto shape = [&](auto value) { return r.shape_recorded ? stat(value) : std::string(); };
  const std::vector<std::string> fields = {
      Quote(r.experiment), Quote(r.problem), Quote(r.planner), fmt::format("{}", r.run),
      fmt::format("{}", r.seed), r.status, fmt::format("{}", r.time_s), stat(s.nodes),
      stat(s.edges), stat(s.components), stat(s.regrasps),
      stat(s.regrasps_before_minimisation), stat(s.counters.ik_solves),
      stat(s.counters.fc_tests), stat(s.counters.collision_checks), stat(s.path_length),
      r.valid, Quote(r.params), stat(s.samples), stat(s.time_graph), stat(s.time_search),
      shape(s.rotation_travelled), shape(s.start_goal_angle), shape(s.short_transfers),
      shape(s.regrasps_lower_bound), stat(s.min_eps_l1), stat(s.min_friction),
      stat(s.max_approach_angle), stat(s.first_cost), stat(s.first_cost_time),
      stat(s.final_cost), stat(s.final_cost_time), stat(s.optimise_rounds),
      r.stats ? CostHistoryField(s.cost_history) : std::string(),
      fmt::format("{}", r.time_limit_s), fmt::format("{}", r.optimise_time_s),
      fmt::format("{}", r.memory_limit_mb),
      fmt::format("{}", r.max_rss_mb), Quote(r.host), Quote(r.start_time),
      Quote(OneLine(r.message))};
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i == 0 ? "" : ",") + fields[i];
  return out + "\n";
}

std::vector<RunRecord> ReadRunsCsv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot read the file", file.string()));
  // The current header, or the header of an older dexplan: the same columns in the same
  // order, without some of those added later (`valid`, the plan-shape and margin columns,
  // the anytime improvement's columns).
  const std::vector<std::string>& current = RunCsvColumns();
  std::string line;
  std::vector<std::string> header;
  if (std::getline(in, line)) header = SplitCsv(line);
  const auto has = [&](const std::string& column) {
    return std::find(header.begin(), header.end(), column) != header.end();
  };
  std::vector<std::string> expected;
  for (const std::string& column : current) {
    if (!AddedLater(column) || has(column)) {
      expected.push_back(column);
    }
  }
  if (header != expected) {
    throw InputError(fmt::format("{}:1: expected the runs.csv header '{}'", file.string(),
                                 RunCsvHeader().substr(0, RunCsvHeader().size() - 1)));
  }
  std::vector<RunRecord> out;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCsv(line);
    if (f.size() != header.size()) {
      throw InputError(fmt::format("{}:{}: expected {} columns, got {}", file.string(),
                                   line_number, header.size(), f.size()));
    }
    // The field of a column by name ("" for a column an older file lacks).
    auto field = [&](const std::string& name) -> const std::string& {
      static const std::string kEmpty;
      const auto it = std::find(header.begin(), header.end(), name);
      return it == header.end() ? kEmpty : f[static_cast<std::size_t>(it - header.begin())];
    };
    const auto where = [&](const std::string& name) {
      return fmt::format("{}:{}: column {}", file.string(), line_number, name);
    };
    auto number = [&](const std::string& name) { return ParseNumber(field(name), where(name)); };
    auto integer = [&](const std::string& name) {
      const std::string& text = field(name);
      try {
        std::size_t used = 0;
        const long long v = std::stoll(text, &used);
        if (used != text.size()) throw std::invalid_argument("trailing");
        return v;
      } catch (const std::exception&) {
        throw InputError(fmt::format("{}: expected an integer, got '{}'", where(name), text));
      }
    };
    RunRecord r;
    r.experiment = field("experiment");
    r.problem = field("problem");
    r.planner = field("planner");
    r.run = static_cast<int>(integer("run"));
    const std::string& seed = field("seed");
    try {
      std::size_t used = 0;
      r.seed = std::stoull(seed, &used);
      if (used != seed.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}: expected a seed, got '{}'", where("seed"), seed));
    }
    r.status = field("status");
    if (r.status.empty()) throw InputError(fmt::format("{}: expected a status", where("status")));
    r.valid = field("valid");
    if (!r.valid.empty() && r.valid != "true" && r.valid != "false") {
      throw InputError(
          fmt::format("{}: expected true, false or nothing, got '{}'", where("valid"), r.valid));
    }
    r.time_s = number("time_s");
    if (!field("nodes").empty()) {
      PlanStatistics& stats = r.stats.emplace();
      stats.nodes = static_cast<int>(integer("nodes"));
      stats.edges = static_cast<int>(integer("edges"));
      stats.components = static_cast<int>(integer("components"));
      stats.regrasps = static_cast<int>(integer("regrasps"));
      stats.regrasps_before_minimisation = static_cast<int>(integer("regrasps_before_min"));
      stats.counters.ik_solves = integer("ik_solves");
      stats.counters.fc_tests = integer("fc_tests");
      stats.counters.collision_checks = integer("collision_checks");
      stats.path_length = number("path_length");
      stats.samples = static_cast<int>(integer("samples"));
      stats.time_graph = number("time_graph_s");
      stats.time_search = number("time_search_s");
      if (!field("rotation_rad").empty()) {
        stats.rotation_travelled = number("rotation_rad");
        stats.start_goal_angle = number("start_goal_angle_rad");
        stats.short_transfers = static_cast<int>(integer("short_transfers"));
        stats.regrasps_lower_bound = static_cast<int>(integer("regrasps_lower_bound"));
      } else {
        r.shape_recorded = false;
      }
      if (!field("min_eps_l1").empty()) {
        stats.min_eps_l1 = number("min_eps_l1");
        stats.min_friction = number("min_friction");
      }
      if (!field("max_approach_angle_rad").empty()) {
        stats.max_approach_angle = number("max_approach_angle_rad");
      }
      if (!field("first_cost").empty()) {
        stats.first_cost = number("first_cost");
        stats.first_cost_time = number("first_cost_time_s");
        stats.final_cost = number("final_cost");
        stats.final_cost_time = number("final_cost_time_s");
        stats.optimise_rounds = static_cast<int>(integer("optimise_rounds"));
        stats.cost_history = ParseCostHistory(field("cost_history"), where("cost_history"));
      }
    }
    r.params = field("params");
    r.time_limit_s = number("time_limit_s");
    if (has("optimise_time_s")) r.optimise_time_s = number("optimise_time_s");
    r.memory_limit_mb = number("memory_limit_mb");
    r.max_rss_mb = number("max_rss_mb");
    r.host = field("host");
    r.start_time = field("start_time");
    r.message = field("message");
    out.push_back(std::move(r));
  }
  return out;
}

void WriteRunsCsv(const std::filesystem::path& file, const std::vector<RunRecord>& records) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  std::string text = RunCsvHeader();
  for (const RunRecord& r : records) text += ToCsvRow(r);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw InputError(fmt::format("{}: cannot write: {}", tmp.string(), std::strerror(errno)));
  }
  if (!internal::WriteFully(fd, text)) {
    ::close(fd);
    throw InputError(fmt::format("{}: write failed: {}", tmp.string(), std::strerror(errno)));
  }
  ::fsync(fd);
  ::close(fd);
  std::filesystem::rename(tmp, file);
}

RunsCsvAppender::RunsCsvAppender(const std::filesystem::path& file) : file_(file) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) {
    throw InputError(fmt::format("{}: cannot append: {}", file.string(), std::strerror(errno)));
  }
}

RunsCsvAppender::~RunsCsvAppender() { ::close(fd_); }

void RunsCsvAppender::Append(const RunRecord& record) {
  if (!internal::WriteFully(fd_, ToCsvRow(record))) {
    throw InputError(fmt::format("{}: write failed: {}", file_.string(), std::strerror(errno)));
  }
  ::fsync(fd_);
}

std::string ToJsonLine(const RunRecord& r) {
  nlohmann::json j;
  to_json(j, r);
  // With timings: the batch process writes time_graph_s and time_search_s.
  j["stats"] = r.stats ? nlohmann::json::parse(PlanStatisticsToJson(*r.stats))
                       : nlohmann::json(nullptr);
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

RunRecord FromJsonLine(const std::string& line) {
  try {
    const nlohmann::json j = nlohmann::json::parse(line);
    RunRecord r;
    from_json(j, r);
    const nlohmann::json& stats = j.at("stats");
    if (!stats.is_null()) r.stats = PlanStatisticsFromJson(stats.dump(), "run record: stats");
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("run record: {}", e.what()));
  }
}

void SortRecords(std::vector<RunRecord>* records) {
  std::stable_sort(records->begin(), records->end(), [](const RunRecord& a, const RunRecord& b) {
    if (a.experiment != b.experiment) return a.experiment < b.experiment;
    return a.run < b.run;
  });
}

}  // namespace dexplan
