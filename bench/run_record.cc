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
      "collision_checks", "path_length", "params", "samples", "time_graph_s", "time_search_s",
      "time_limit_s", "memory_limit_mb", "max_rss_mb", "host", "start_time", "message"};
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
      Quote(r.params), stat(r.samples), stat(r.time_graph_s), stat(r.time_search_s),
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
  std::string line;
  if (!std::getline(in, line) || line + "\n" != RunCsvHeader()) {
    throw InputError(fmt::format("{}:1: expected the runs.csv header '{}'", file.string(),
                                 RunCsvHeader().substr(0, RunCsvHeader().size() - 1)));
  }
  std::vector<RunRecord> out;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCsv(line);
    const auto where = [&](std::size_t column) {
      return fmt::format("{}:{}: column {}", file.string(), line_number,
                         column < RunCsvColumns().size() ? RunCsvColumns()[column] : "?");
    };
    if (f.size() != RunCsvColumns().size()) {
      throw InputError(fmt::format("{}:{}: expected {} columns, got {}", file.string(),
                                   line_number, RunCsvColumns().size(), f.size()));
    }
    auto number = [&](std::size_t column) {
      try {
        std::size_t used = 0;
        const double v = std::stod(f[column], &used);
        if (used != f[column].size()) throw std::invalid_argument("trailing");
        return v;
      } catch (const std::exception&) {
        throw InputError(fmt::format("{}: expected a number, got '{}'", where(column), f[column]));
      }
    };
    auto integer = [&](std::size_t column) {
      try {
        std::size_t used = 0;
        const long long v = std::stoll(f[column], &used);
        if (used != f[column].size()) throw std::invalid_argument("trailing");
        return v;
      } catch (const std::exception&) {
        throw InputError(
            fmt::format("{}: expected an integer, got '{}'", where(column), f[column]));
      }
    };
    RunRecord r;
    r.experiment = f[0];
    r.problem = f[1];
    r.planner = f[2];
    r.run = static_cast<int>(integer(3));
    try {
      std::size_t used = 0;
      r.seed = std::stoull(f[4], &used);
      if (used != f[4].size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}: expected a seed, got '{}'", where(4), f[4]));
    }
    r.status = f[5];
    if (r.status.empty()) throw InputError(fmt::format("{}: expected a status", where(5)));
    r.time_s = number(6);
    r.has_stats = !f[7].empty();
    if (r.has_stats) {
      r.nodes = static_cast<int>(integer(7));
      r.edges = static_cast<int>(integer(8));
      r.components = static_cast<int>(integer(9));
      r.regrasps = static_cast<int>(integer(10));
      r.regrasps_before_min = static_cast<int>(integer(11));
      r.ik_solves = integer(12);
      r.fc_tests = integer(13);
      r.collision_checks = integer(14);
      r.path_length = number(15);
      r.samples = static_cast<int>(integer(17));
      r.time_graph_s = number(18);
      r.time_search_s = number(19);
    }
    r.params = f[16];
    r.time_limit_s = number(20);
    r.memory_limit_mb = number(21);
    r.max_rss_mb = number(22);
    r.host = f[23];
    r.start_time = f[24];
    r.message = f[25];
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
