// SPDX-License-Identifier: BSD-3-Clause
#include "bench/bench_config.h"

#include <fnmatch.h>

#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/config_node.h"
#include "core/errors.h"
#include "planning/planner.h"
#include "planning/planner_options_io.h"

namespace dexplan {
namespace {

// Settings an experiment entry inherits from the top level and may override.
struct RunSettings {
  int runs = 200;
  std::uint64_t base_seed = 1;
  double time_limit = 60.0;
  double optimise_time = 0.0;
  double memory_limit = 4096.0;
  double kill_grace = 10.0;
  bool validate = true;
};

void ReadRunSettings(const ConfigNode& node, RunSettings* s) {
  if (const auto n = node.Find("runs")) {
    s->runs = n->AsInt();
    if (s->runs < 1) n->Fail("a number of runs >= 1");
  }
  if (const auto n = node.Find("base_seed")) {
    const int seed = n->AsInt();
    if (seed < 0) n->Fail("a seed >= 0");
    s->base_seed = static_cast<std::uint64_t>(seed);
  }
  if (const auto n = node.Find("time_limit")) {
    s->time_limit = n->AsDouble();
    if (!(s->time_limit > 0.0)) n->Fail("a time limit > 0 (s)");
  }
  if (const auto n = node.Find("optimise_time")) {
    s->optimise_time = n->AsDouble();
    if (!(s->optimise_time >= 0.0)) n->Fail("an optimisation time >= 0 (s; 0: off)");
  }
  if (const auto n = node.Find("memory_limit")) {
    s->memory_limit = n->AsDouble();
    if (!(s->memory_limit >= 0.0)) n->Fail("a memory limit >= 0 (MiB; 0: none)");
  }
  if (const auto n = node.Find("kill_grace")) {
    s->kill_grace = n->AsDouble();
    if (!(s->kill_grace >= 0.0)) n->Fail("a grace time >= 0 (s)");
  }
  if (const auto n = node.Find("validate")) s->validate = n->AsBool();
}

// A list of names, or one name.
std::vector<ConfigNode> NameList(const ConfigNode& node) {
  if (node.IsScalar()) return {node};
  if (!node.IsSequence() || node.Elements().empty()) node.Fail("a name or a non-empty list");
  return node.Elements();
}

}  // namespace

BenchConfig LoadBenchConfig(const std::filesystem::path& file) {
  const ConfigNode root = ConfigNode::LoadFile(file);
  if (!root.IsMap()) root.Fail("a benchmark mapping (docs/bench-format.md)");
  root.ExpectKeys({"name", "runs", "base_seed", "time_limit", "optimise_time", "memory_limit",
                   "kill_grace", "validate", "problems", "parameter_sets", "experiments"});
  BenchConfig config;
  config.source = file;
  config.name = root.GetString("name", file.stem().string());
  RunSettings defaults;
  ReadRunSettings(root, &defaults);

  std::map<std::string, std::filesystem::path> problems;
  const ConfigNode problems_node = root.Child("problems");
  if (!problems_node.IsMap() || problems_node.Entries().empty()) {
    problems_node.Fail("a mapping NAME: PROBLEM.yaml");
  }
  for (const auto& [name, value] : problems_node.Entries()) {
    problems[name] = value.ResolvePath(value.AsString());
  }

  std::map<std::string, DmpPlannerOptions> params;
  params["default"] = DmpPlannerOptions{};
  if (const auto sets = root.Find("parameter_sets")) {
    if (!sets->IsMap()) sets->Fail("a mapping NAME: {options} or NAME: OPTIONS.yaml");
    for (const auto& [name, value] : sets->Entries()) {
      params[name] = value.IsScalar() ? LoadDmpPlannerOptions(value.ResolvePath(value.AsString()))
                                      : ReadDmpPlannerOptions(value);
    }
  }

  const ConfigNode experiments = root.Child("experiments");
  if (!experiments.IsSequence() || experiments.Elements().empty()) {
    experiments.Fail("a non-empty list of experiments");
  }
  std::set<std::string> names;
  for (const ConfigNode& entry : experiments.Elements()) {
    if (!entry.IsMap()) entry.Fail("an experiment mapping");
    entry.ExpectKeys({"problems", "planners", "parameters", "runs", "base_seed", "time_limit",
                      "optimise_time", "memory_limit", "kill_grace", "validate"});
    RunSettings settings = defaults;
    ReadRunSettings(entry, &settings);
    std::vector<ConfigNode> param_names;
    if (const auto p = entry.Find("parameters")) param_names = NameList(*p);
    for (const ConfigNode& problem : NameList(entry.Child("problems"))) {
      const std::string problem_name = problem.AsString();
      if (problems.count(problem_name) == 0) problem.Fail("a name from 'problems'");
      for (const ConfigNode& planner : NameList(entry.Child("planners"))) {
        const std::string planner_name = planner.AsString();
        const std::vector<std::string> planners = PlannerNames();
        if (std::find(planners.begin(), planners.end(), planner_name) == planners.end()) {
          planner.Fail(fmt::format("{}", fmt::join(planners, " or ")));
        }
        const std::size_t num_params = param_names.empty() ? 1 : param_names.size();
        for (std::size_t k = 0; k < num_params; ++k) {
          const std::string param_name =
              param_names.empty() ? std::string("default") : param_names[k].AsString();
          if (params.count(param_name) == 0) {
            param_names[k].Fail("a name from 'parameter_sets' (or 'default')");
          }
          BenchExperiment e;
          e.problem = problem_name;
          e.problem_file = problems[problem_name];
          e.planner = planner_name;
          e.params = param_name;
          e.name = problem_name + "." + planner_name +
                   (param_name == "default" ? "" : "." + param_name);
          e.options = params[param_name];
          e.runs = settings.runs;
          e.base_seed = settings.base_seed;
          e.time_limit = settings.time_limit;
          e.optimise_time = settings.optimise_time;
          e.memory_limit = settings.memory_limit;
          e.kill_grace = settings.kill_grace;
          e.validate = settings.validate;
          if (!names.insert(e.name).second) {
            throw InputError(fmt::format("{}: experiment '{}' is listed twice", entry.Where(),
                                         e.name));
          }
          config.experiments.push_back(std::move(e));
        }
      }
    }
  }
  return config;
}

std::vector<BenchExperiment> SelectExperiments(const std::vector<BenchExperiment>& experiments,
                                               const std::vector<std::string>& patterns) {
  if (patterns.empty()) return experiments;
  std::vector<BenchExperiment> out;
  std::vector<bool> used(patterns.size(), false);
  for (const BenchExperiment& e : experiments) {
    bool keep = false;
    for (std::size_t i = 0; i < patterns.size(); ++i) {
      if (fnmatch(patterns[i].c_str(), e.name.c_str(), 0) == 0) {
        keep = true;
        used[i] = true;
      }
    }
    if (keep) out.push_back(e);
  }
  for (std::size_t i = 0; i < patterns.size(); ++i) {
    if (!used[i]) {
      std::string all;
      for (const BenchExperiment& e : experiments) all += (all.empty() ? "" : ", ") + e.name;
      throw InputError(fmt::format("--only {}: matches no experiment (experiments: {})",
                                   patterns[i], all));
    }
  }
  return out;
}

std::vector<RunSpec> MakeBenchRuns(const std::vector<BenchExperiment>& experiments,
                                   int runs_override) {
  std::vector<RunSpec> out;
  for (const BenchExperiment& e : experiments) {
    const auto runs = MakeRuns(e.name, runs_override > 0 ? runs_override : e.runs, e.base_seed);
    out.insert(out.end(), runs.begin(), runs.end());
  }
  return out;
}

}  // namespace dexplan
