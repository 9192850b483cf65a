// SPDX-License-Identifier: BSD-3-Clause
// `dexplan quality`: force closure and quality measures of grasps (docs/quality.md).
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/config_node.h"
#include "core/errors.h"
#include "core/object_model.h"
#include "core/problem.h"
#include "grasp/grasp_io.h"
#include "grasp/quality.h"

namespace dexplan::cli {
namespace {

struct QualityArgs {
  std::string contacts;
  std::string object;
  std::string csv;
  std::string out;
  bool json = false;
  bool no_eps_linf = false;
  double tolerance = kDefaultContactTolerance;
};

QualityOptions MakeOptions(const QualityArgs& args) {
  QualityOptions options;
  options.compute_eps_linf = !args.no_eps_linf;
  return options;
}

void PrintText(const GraspSpec& spec, const QualityResult& q, std::ostream& out) {
  out << fmt::format("grasp          {} contacts, model {}, mu {:g}, {} edges{}, {} wrenches\n",
                     spec.contacts.size(), ContactModelName(spec.model.type), spec.model.mu,
                     spec.model.cone_edges,
                     spec.model.type == ContactType::kSoftFinger
                         ? fmt::format(", gamma {:g} m", spec.model.torsional_friction)
                         : "",
                     q.num_wrenches);
  out << fmt::format("force_closure  {}\n", q.force_closure ? "yes" : "no");
  out << fmt::format("rank           {}\n", q.rank);
  out << fmt::format("d_star         {:.6g}\n", q.d_star);
  out << fmt::format("eps_l1         {:.6g}\n", q.eps_l1);
  if (q.force_closure && !q.eps_linf_computed) {
    out << fmt::format("eps_linf       not computed ({})\n", q.message);
  } else {
    out << fmt::format("eps_linf       {:.6g}\n", q.eps_linf);
  }
  out << fmt::format("volume         {:.6g}\n", q.volume);
  out << fmt::format("rho            {:.6g} m\n", q.rho);
}

void PrintJson(const QualityResult& q, std::ostream& out) {
  nlohmann::ordered_json j;
  j["force_closure"] = q.force_closure;
  j["rank"] = q.rank;
  j["d_star"] = q.d_star;
  j["eps_l1"] = q.eps_l1;
  if (q.force_closure && !q.eps_linf_computed) {
    j["eps_linf"] = nullptr;
  } else {
    j["eps_linf"] = q.eps_linf;
  }
  j["volume"] = q.volume;
  j["rho"] = q.rho;
  out << j.dump() << "\n";
}

void RunSingle(const QualityArgs& args, std::ostream& out) {
  std::optional<ObjectModel> object;
  if (!args.object.empty()) {
    const ConfigNode root = ConfigNode::LoadFile(args.object);
    if (!root.IsMap()) root.Fail("a map with an object: entry");
    object = LoadObject(root.Child("object"));
  }
  GraspSpec spec = LoadContactsFile(
      args.contacts, object ? NormalSource::kObject : NormalSource::kFile);
  if (object) AttachToObject(*object, args.tolerance, args.contacts, &spec);
  const WrenchScale scale = ResolveWrenchScale(spec, object ? &*object : nullptr, args.contacts);
  const QualityResult q =
      EvaluateGraspQuality(spec.contacts, spec.model, scale, MakeOptions(args), args.contacts);
  if (q.status != SolverStatus::kSuccess) {
    // qhull or the LP failing on valid input is unexpected: exit 3 with what failed.
    throw std::runtime_error(fmt::format("{}: {} ({})", args.contacts, ToString(q.status),
                                         q.message));
  }
  if (args.json) {
    PrintJson(q, out);
  } else {
    PrintText(spec, q, out);
  }
}

// Progress on stderr: a redrawn bar on a terminal, otherwise about ten plain lines.
class Progress {
 public:
  Progress(std::ostream& err, int total)
      : err_(err), total_(total), bar_(&err == &std::cerr && isatty(STDERR_FILENO) != 0) {}
  void Update(int done, int failed) {
    if (bar_) {
      const int width = 40;
      const int filled = total_ > 0 ? width * done / total_ : width;
      if (filled == last_filled_ && done != total_ && done % 100 != 0) return;
      last_filled_ = filled;
      err_ << fmt::format("\r[{}{}] {}/{} rows, {} failed", std::string(filled, '#'),
                          std::string(width - filled, '.'), done, total_, failed)
           << (done == total_ ? "\n" : "") << std::flush;
      return;
    }
    const int step = std::max(1, total_ / 10);
    if (done % step == 0 || done == total_) {
      err_ << fmt::format("dexplan quality: {}/{} rows, {} failed\n", done, total_, failed);
    }
  }
  // A message line that must not be drawn over by the bar.
  void Message(const std::string& text) {
    err_ << (bar_ ? "\r\033[K" : "") << text << "\n";
  }

 private:
  std::ostream& err_;
  int total_;
  bool bar_;
  int last_filled_ = -1;
};

bool IsDataLine(const std::string& line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  return first != std::string::npos && line[first] != '#';
}

void RunCsv(const QualityArgs& args, std::ostream& err) {
  std::ifstream in(args.csv);
  if (!in) throw InputError(args.csv + ": cannot open file");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  if (lines.empty()) throw InputError(args.csv + ":1: expected a header line, got an empty file");
  const int max_contacts = ParseGraspCsvHeader(lines[0], args.csv);
  int total = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) total += IsDataLine(lines[i]) ? 1 : 0;

  std::ofstream out(args.out);
  if (!out) throw InputError(args.out + ": cannot open file for writing");
  out << QualityCsvHeader() << "\n" << std::flush;
  const QualityOptions options = MakeOptions(args);
  Progress progress(err, total);
  int done = 0;
  int failed = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (!IsDataLine(lines[i])) continue;
    const int line_number = static_cast<int>(i) + 1;
    try {
      const GraspCsvRow row = ParseGraspCsvRow(lines[i], line_number, max_contacts, args.csv);
      const std::string where = fmt::format("{}:{}", args.csv, line_number);
      const WrenchScale scale = ResolveWrenchScale(row.spec, nullptr, where);
      const QualityResult q =
          EvaluateGraspQuality(row.spec.contacts, row.spec.model, scale, options, where);
      out << QualityCsvLine(line_number, row.id, q) << "\n";
      if (q.status != SolverStatus::kSuccess) {
        ++failed;
        progress.Message(fmt::format("dexplan: error: {}:{}: {}: {}", args.csv, line_number,
                                     ToString(q.status), q.message));
      }
    } catch (const InputError& e) {
      ++failed;
      out << QualityCsvErrorLine(line_number, GraspCsvRowId(lines[i]), e.what()) << "\n";
      progress.Message(std::string("dexplan: error: ") + e.what());
    }
    out.flush();  // a result is on disk as soon as it is computed
    progress.Update(++done, failed);
  }
  if (!out) throw std::runtime_error(args.out + ": write failed");
  if (failed > 0) {
    throw InputError(fmt::format("{}: {} of {} rows failed (listed above; their output rows "
                                 "have status error); the other results are in {}",
                                 args.csv, failed, total, args.out));
  }
}

}  // namespace

void AddQualityCommand(CLI::App* app, std::ostream& out, std::ostream& err) {
  CLI::App* cmd = app->add_subcommand(
      "quality",
      "Force closure and quality measures (rank, d*, eps_L1, eps_Linf, hull volume) of grasps "
      "given as contacts, as points on an object, or in bulk from a CSV file "
      "(docs/quality.md).");
  auto args = std::make_shared<QualityArgs>();
  cmd->add_option("--contacts", args->contacts,
                  "Contacts file, JSON or YAML: points, normals (into the object), optional mu, "
                  "edges, model, gamma, rho, center");
  cmd->add_option("--object", args->object,
                  "YAML file with an object: map (as in problem files); contact normals are "
                  "taken from its mesh");
  cmd->add_option("--tolerance", args->tolerance,
                  "With --object: largest distance (m) of a contact point from the surface")
      ->capture_default_str();
  cmd->add_flag("--json", args->json,
                "Print one JSON object: force_closure, rank, d_star, eps_l1, eps_linf, volume, "
                "rho");
  cmd->add_option("--csv", args->csv, "Batch mode: one grasp per row (docs/quality.md)");
  cmd->add_option("--out", args->out, "Batch mode: output CSV, written row by row");
  cmd->add_flag("--no-eps-linf", args->no_eps_linf,
                "Skip eps_Linf (its Minkowski-sum hull costs seconds for 4 contacts)");
  cmd->callback([args, &out, &err] {
    if (!args->csv.empty()) {
      if (!args->contacts.empty() || !args->object.empty() || args->json) {
        throw InputError("quality: --csv cannot be combined with --contacts, --object or --json");
      }
      if (args->out.empty()) throw InputError("quality: --csv needs --out OUT.csv");
      RunCsv(*args, err);
      return;
    }
    if (!args->out.empty()) throw InputError("quality: --out is only used with --csv");
    if (args->contacts.empty()) {
      throw InputError("quality: expected --contacts FILE (or --csv IN.csv --out OUT.csv)");
    }
    if (!(args->tolerance >= 0.0)) {
      throw InputError(fmt::format("quality: --tolerance: expected a number >= 0 (m), got {}",
                                   args->tolerance));
    }
    RunSingle(*args, out);
  });
}

}  // namespace dexplan::cli
