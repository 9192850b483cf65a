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
      "time_search_s", "time_limit_s", "memory_limit_mb", "max_rss_mb", "host", "start_time",
      "message"};
  return kColumns;
}

std::string RunCsvHeader() {
  std::string out;
  for (const std::string& c : RunCsvColumns()) out += (out.empty() ? "" : ",") + c;
  return out + "\n";
}

std::string ToCsvRow(const RunRecord& r) {
  auto stat = [&](auto value) { return r.has_stats ? fmt::format("{}", value) : std::string(); };
  const std::vector<std::string> fields = {
      Quote(r.experiment), Quote(r.problem), Quote(r.planner), fmt::format("{}", r.run),
      fmt::format("{}", r.seed), r.status, fmt::format("{}", r.time_s), stat(r.nodes),
      stat(r.edges), stat(r.components), stat(r.regrasps), stat(r.regrasps_before_min),
      stat(r.ik_solves), stat(r.fc_tests), stat(r.collision_checks), stat(r.path_length),
      r.valid, Quote(r.params), stat(r.samples), stat(r.time_graph_s), stat(r.time_search_s),
      fmt::format("{}", r.time_limit_s), fmt::format("{}", r.memory_limit_mb),
      fmt::format("{}", r.max_rss_mb), Quote(r.host), Quote(r.start_time),
      Quote(OneLine(r.message))};
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i == 0 ? "" : ",") + fields[i];
  return out + "\n";
}

std::vector<RunRecord> ReadRunsCsv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot read the file", file.string()));
  // The current header, or the header of a dexplan from before the `valid` column.
  const std::vector<std::string>& current = RunCsvColumns();
  std::vector<std::string> legacy = current;
  legacy.erase(std::find(legacy.begin(), legacy.end(), "valid"));
  std::string line;
  std::vector<std::string> header;
  if (std::getline(in, line)) header = SplitCsv(line);
  if (header != current && header != legacy) {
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
    // The field of a column by name ("" for `valid` in a legacy file).
    auto field = [&](const std::string& name) -> const std::string& {
      static const std::string kEmpty;
      const auto it = std::find(header.begin(), header.end(), name);
      return it == header.end() ? kEmpty : f[static_cast<std::size_t>(it - header.begin())];
    };
    const auto where = [&](const std::string& name) {
      return fmt::format("{}:{}: column {}", file.string(), line_number, name);
    };
    auto number = [&](const std::string& name) {
      const std::string& text = field(name);
      try {
        std::size_t used = 0;
        const double v = std::stod(text, &used);
        if (used != text.size()) throw std::invalid_argument("trailing");
        return v;
      } catch (const std::exception&) {
        throw InputError(fmt::format("{}: expected a number, got '{}'", where(name), text));
      }
    };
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
    r.has_stats = !field("nodes").empty();
    if (r.has_stats) {
      r.nodes = static_cast<int>(integer("nodes"));
      r.edges = static_cast<int>(integer("edges"));
      r.components = static_cast<int>(integer("components"));
      r.regrasps = static_cast<int>(integer("regrasps"));
      r.regrasps_before_min = static_cast<int>(integer("regrasps_before_min"));
      r.ik_solves = integer("ik_solves");
      r.fc_tests = integer("fc_tests");
      r.collision_checks = integer("collision_checks");
      r.path_length = number("path_length");
      r.samples = static_cast<int>(integer("samples"));
      r.time_graph_s = number("time_graph_s");
      r.time_search_s = number("time_search_s");
    }
    r.params = field("params");
    r.time_limit_s = number("time_limit_s");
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
  nlohmann::json j = {{"experiment", r.experiment},
                      {"problem", r.problem},
                      {"planner", r.planner},
                      {"run", r.run},
                      {"seed", r.seed},
                      {"status", r.status},
                      {"valid", r.valid},
                      {"time_s", r.time_s},
                      {"has_stats", r.has_stats},
                      {"nodes", r.nodes},
                      {"edges", r.edges},
                      {"components", r.components},
                      {"regrasps", r.regrasps},
                      {"regrasps_before_min", r.regrasps_before_min},
                      {"ik_solves", r.ik_solves},
                      {"fc_tests", r.fc_tests},
                      {"collision_checks", r.collision_checks},
                      {"path_length", r.path_length},
                      {"params", r.params},
                      {"samples", r.samples},
                      {"time_graph_s", r.time_graph_s},
                      {"time_search_s", r.time_search_s},
                      {"time_limit_s", r.time_limit_s},
                      {"memory_limit_mb", r.memory_limit_mb},
                      {"max_rss_mb", r.max_rss_mb},
                      {"host", r.host},
                      {"start_time", r.start_time},
                      {"message", r.message}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

RunRecord FromJsonLine(const std::string& line) {
  try {
    const nlohmann::json j = nlohmann::json::parse(line);
    RunRecord r;
    j.at("experiment").get_to(r.experiment);
    j.at("problem").get_to(r.problem);
    j.at("planner").get_to(r.planner);
    j.at("run").get_to(r.run);
    j.at("seed").get_to(r.seed);
    j.at("status").get_to(r.status);
    j.at("valid").get_to(r.valid);
    j.at("time_s").get_to(r.time_s);
    j.at("has_stats").get_to(r.has_stats);
    j.at("nodes").get_to(r.nodes);
    j.at("edges").get_to(r.edges);
    j.at("components").get_to(r.components);
    j.at("regrasps").get_to(r.regrasps);
    j.at("regrasps_before_min").get_to(r.regrasps_before_min);
    j.at("ik_solves").get_to(r.ik_solves);
    j.at("fc_tests").get_to(r.fc_tests);
    j.at("collision_checks").get_to(r.collision_checks);
    j.at("path_length").get_to(r.path_length);
    j.at("params").get_to(r.params);
    j.at("samples").get_to(r.samples);
    j.at("time_graph_s").get_to(r.time_graph_s);
    j.at("time_search_s").get_to(r.time_search_s);
    j.at("time_limit_s").get_to(r.time_limit_s);
    j.at("memory_limit_mb").get_to(r.memory_limit_mb);
    j.at("max_rss_mb").get_to(r.max_rss_mb);
    j.at("host").get_to(r.host);
    j.at("start_time").get_to(r.start_time);
    j.at("message").get_to(r.message);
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
