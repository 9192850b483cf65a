// SPDX-License-Identifier: BSD-3-Clause
#include "bench/bench_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/version.h"
#include "planning/planner_status.h"

namespace dexplan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The status enum of the OMPL log: PlannerStatus names, then crash.
const std::vector<std::string>& StatusNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (PlannerStatus s : {PlannerStatus::kSolved, PlannerStatus::kTimeout,
                            PlannerStatus::kInvalidStart, PlannerStatus::kInvalidGoal,
                            PlannerStatus::kGraphLimit, PlannerStatus::kInterrupted,
                            PlannerStatus::kFailure, PlannerStatus::kInvalidPlan}) {
      names.emplace_back(ToString(s));
    }
    names.emplace_back("crash");
    return names;
  }();
  return kNames;
}

struct MinMeanMax {
  double min = kNaN, mean = kNaN, max = kNaN;
};

MinMeanMax Stats(const std::vector<double>& v) {
  MinMeanMax s;
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  return s;
}

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Times: 3 significant digits, at most 2 decimals.
std::string Time(double t) {
  if (std::isnan(t)) return "–";
  if (t < 10.0) return fmt::format("{:.2f}", t);
  if (t < 100.0) return fmt::format("{:.1f}", t);
  return fmt::format("{:.0f}", t);
}

std::string Count(double n, int decimals = 0) {
  if (std::isnan(n)) return "–";
  return fmt::format("{:.{}f}", n, decimals);
}

// "passed / re-checked" for the solved runs' plans; "–" when none was re-checked; a note
// when some solved plans were not (validate: false, or rows from an older dexplan).
std::string ValidPlans(const ExperimentSummary& s) {
  if (s.validated == 0) return "–";
  std::string text = fmt::format("{}/{}", s.validated - s.invalid, s.validated);
  if (s.validated < s.solved) text += fmt::format(" ({} not checked)", s.solved - s.validated);
  return text;
}

// The column label of an experiment within its problem's table.
std::string MethodLabel(const ExperimentSummary& s) {
  return s.params == "default" ? s.planner : s.planner + " (" + s.params + ")";
}

void WriteText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw InputError(fmt::format("{}: cannot write the file", file.string()));
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// Problems in the order their first run started (start_time, ISO 8601 UTC, compares as
// text; ties by name): the benchmark file's order when it ran as one batch, e.g. the seed's
// Tables I-III, sphere, box, pencil. The records themselves are sorted by experiment name
// (SortRecords), which would put the box first.
std::vector<std::string> Problems(const std::vector<RunRecord>& records) {
  std::map<std::string, std::string> first_start;
  for (const RunRecord& r : records) {
    const auto [it, inserted] = first_start.emplace(r.problem, r.start_time);
    if (!inserted && r.start_time < it->second) it->second = r.start_time;
  }
  std::vector<std::pair<std::string, std::string>> order;  // (start, problem)
  for (const auto& [problem, start] : first_start) order.emplace_back(start, problem);
  std::sort(order.begin(), order.end());
  std::vector<std::string> problems;
  for (const auto& entry : order) problems.push_back(entry.second);
  return problems;
}

}  // namespace

std::vector<ExperimentSummary> Summarise(const std::vector<RunRecord>& records) {
  std::map<std::string, std::vector<const RunRecord*>> by_experiment;
  for (const RunRecord& r : records) by_experiment[r.experiment].push_back(&r);
  std::vector<ExperimentSummary> out;
  for (const auto& [name, runs] : by_experiment) {
    ExperimentSummary s;
    s.experiment = name;
    s.problem = runs.front()->problem;
    s.planner = runs.front()->planner;
    s.params = runs.front()->params;
    std::vector<double> times, nodes, regrasps, rotation, start_goal, short_transfers, bound;
    double time_all = 0.0;
    for (const RunRecord* r : runs) {
      ++s.runs;
      time_all += r->time_s;
      s.time_limit = std::max(s.time_limit, r->time_limit_s);
      if (r->solved()) {
        ++s.solved;
        if (!r->valid.empty()) ++s.validated;
        if (r->invalid()) ++s.invalid;
        times.push_back(r->time_s);
        if (r->stats) {
          nodes.push_back(r->stats->nodes);
          regrasps.push_back(r->stats->regrasps);
          rotation.push_back(r->stats->rotation_travelled * 180.0 / M_PI);
          start_goal.push_back(r->stats->start_goal_angle * 180.0 / M_PI);
          short_transfers.push_back(r->stats->short_transfers);
          bound.push_back(r->stats->regrasps_lower_bound);
        }
      } else if (r->status == "timeout") {
        ++s.timeouts;
      } else if (r->status == "crash") {
        ++s.crashes;
      } else {
        ++s.other_failures;
      }
    }
    const MinMeanMax t = Stats(times), n = Stats(nodes), g = Stats(regrasps);
    s.time_min = t.min;
    s.time_mean = t.mean;
    s.time_max = t.max;
    s.time_median = Median(times);
    s.time_mean_all = time_all / static_cast<double>(s.runs);
    s.nodes_min = n.min;
    s.nodes_mean = n.mean;
    s.nodes_max = n.max;
    s.regrasps_min = g.min;
    s.regrasps_mean = g.mean;
    s.regrasps_max = g.max;
    const MinMeanMax a = Stats(rotation);
    s.rotation_min = a.min;
    s.rotation_mean = a.mean;
    s.rotation_max = a.max;
    s.start_goal_angle_mean = Stats(start_goal).mean;
    s.short_transfers_mean = Stats(short_transfers).mean;
    s.regrasps_lower_bound_mean = Stats(bound).mean;
    out.push_back(s);
  }
  return out;
}

std::string SummaryMarkdown(const std::vector<RunRecord>& records) {
  const std::vector<ExperimentSummary> summaries = Summarise(records);
  std::string md = "# Benchmark summary\n\n";
  md += fmt::format("{} runs in {} experiments (written by `dexplan bench`; "
                    "docs/bench-format.md).\n\n",
                    records.size(), summaries.size());
  md +=
      "Resolution time is the wall-clock time of the whole query (graph construction, A* "
      "search, decomposition, regrasp minimisation and smoothing; `time_s` in runs.csv). "
      "Min / mean / max time, generated nodes (graph nodes) and regrasps are over the "
      "**solved** runs only. A run that did not solve (timeout, crash or another failure) "
      "counts as a failure in the success rate and is left out of those statistics; "
      "\"mean, all runs\" counts every failed run with the time it ran (about its time "
      "limit), which is a lower bound of the mean time to solve. \"Valid plans\" counts the "
      "solved runs whose plan passed `ValidatePlan` (the checks of `dexplan validate`), out "
      "of those re-checked.\n";
  for (const std::string& problem : Problems(records)) {
    std::vector<const ExperimentSummary*> cols;
    for (const ExperimentSummary& s : summaries) {
      if (s.problem == problem) cols.push_back(&s);
    }
    md += fmt::format("\n## Problem: {}\n\n", problem);
    std::string head = "| method |", rule = "| :--- |", sub = "| |";
    for (const ExperimentSummary* s : cols) {
      head += fmt::format(" {} | | |", MethodLabel(*s));
      rule += " ---: | ---: | ---: |";
      sub += " min | mean | max |";
    }
    md += head + "\n" + rule + "\n" + sub + "\n";
    std::string time = "| resolution time (s) |", nodes = "| generated nodes |",
                regrasps = "| regrasps |", bound = "| regrasps, lower bound |",
                rotation = "| object rotation (deg) |", angle = "| start-goal angle (deg) |",
                short_transfers = "| transfers under 1 mm and 1 deg |", success = "| solved |";
    for (const ExperimentSummary* s : cols) {
      time += fmt::format(" {} | {} | {} |", Time(s->time_min), Time(s->time_mean),
                          Time(s->time_max));
      nodes += fmt::format(" {} | {} | {} |", Count(s->nodes_min), Count(s->nodes_mean),
                           Count(s->nodes_max));
      regrasps += fmt::format(" {} | {} | {} |", Count(s->regrasps_min),
                              Count(s->regrasps_mean, 1), Count(s->regrasps_max));
      bound += fmt::format(" | {} | |", Count(s->regrasps_lower_bound_mean, 1));
      rotation += fmt::format(" {} | {} | {} |", Count(s->rotation_min),
                              Count(s->rotation_mean), Count(s->rotation_max));
      angle += fmt::format(" | {} | |", Count(s->start_goal_angle_mean));
      short_transfers += fmt::format(" | {} | |", Count(s->short_transfers_mean, 1));
      success += fmt::format(" {}/{} | {:.0f} % | |", s->solved, s->runs,
                             100.0 * s->solved / std::max(1, s->runs));
    }
    md += time + "\n" + nodes + "\n" + regrasps + "\n" + bound + "\n" + rotation + "\n" +
          angle + "\n" + short_transfers + "\n" + success + "\n\n";
    md += "| experiment | runs | solved | valid plans | timeout | crash | other failures | "
          "median time (s) | mean time, all runs (s) | time limit (s) |\n";
    md += "| :--- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const ExperimentSummary* s : cols) {
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", s->experiment,
                        s->runs, s->solved, ValidPlans(*s), s->timeouts, s->crashes,
                        s->other_failures, Time(s->time_median), Time(s->time_mean_all),
                        Time(s->time_limit));
    }
    // classic / dmp ratios of mean times, per parameter set.
    for (const ExperimentSummary* c : cols) {
      if (c->planner != "classic") continue;
      for (const ExperimentSummary* d : cols) {
        if (d->planner != "dmp" || d->params != c->params) continue;
        md += fmt::format(
            "\nclassic / dmp mean time ({}): {} over solved runs ({} s / {} s), {} over all "
            "runs ({} s / {} s).\n",
            c->params,
            std::isnan(c->time_mean) || std::isnan(d->time_mean)
                ? std::string("–")
                : fmt::format("{:.1f}x", c->time_mean / d->time_mean),
            Time(c->time_mean), Time(d->time_mean),
            fmt::format("{:.1f}x", c->time_mean_all / d->time_mean_all), Time(c->time_mean_all),
            Time(d->time_mean_all));
      }
    }
    const bool any_solved = std::any_of(cols.begin(), cols.end(),
                                        [](const ExperimentSummary* s) { return s->solved > 0; });
    if (any_solved) {
      md += fmt::format("\n![{0} resolution times](plots/{0}_times.svg)\n"
                        "![{0} regrasps per run](plots/{0}_regrasps.svg)\n",
                        problem);
    }
  }
  return md;
}

std::string OmplBenchmarkLog(const std::vector<RunRecord>& runs) {
  DEXPLAN_DEMAND(!runs.empty());
  const RunRecord& first = runs.front();
  std::set<std::string> hosts;
  std::string date = first.start_time;
  double total = 0.0, time_limit = 0.0, memory_limit = 0.0;
  for (const RunRecord& r : runs) {
    hosts.insert(r.host.empty() ? "unknown" : r.host);
    if (!r.start_time.empty() && (date.empty() || r.start_time < date)) date = r.start_time;
    total += r.time_s;
    time_limit = std::max(time_limit, r.time_limit_s);
    memory_limit = std::max(memory_limit, r.memory_limit_mb);
  }
  std::string host_list;
  for (const std::string& h : hosts) host_list += (host_list.empty() ? "" : ",") + h;
  std::string log;
  log += fmt::format("dexplan version {}\n", kVersion);
  log += fmt::format("Experiment {}\n", first.experiment);
  log += fmt::format("Running on {}\n", host_list);
  log += fmt::format("Starting at {}\n", date.empty() ? "unknown" : date);
  log += fmt::format("<<<|\nproblem: {}\nplanner: {}\nparameters: {}\n|>>>\n", first.problem,
                     first.planner, first.params);
  // The runs' own seeds are a per-run property; the experiment-level seed is not one number.
  log += "0 is the random seed\n";
  log += fmt::format("{} seconds per run\n", time_limit);
  log += fmt::format("{} MB per run\n", memory_limit);
  log += fmt::format("{} runs per planner\n", runs.size());
  log += fmt::format("{} seconds spent to collect the data\n", total);
  log += "1 enum type\nstatus";
  for (const std::string& s : StatusNames()) log += "|" + s;
  log += "\n1 planners\n";
  log += fmt::format("dexplan_{}\n", first.planner);
  log += fmt::format("1 common properties\nparameters = {}\n", first.params);
  const std::vector<std::string> properties = {
      "time REAL",           "solved BOOLEAN",         "status ENUM",
      "graph_nodes INTEGER", "graph_edges INTEGER",    "graph_components INTEGER",
      "regrasps INTEGER",    "regrasps_before_min INTEGER", "ik_solves INTEGER",
      "fc_tests INTEGER",    "collision_checks INTEGER", "path_length REAL",
      "samples INTEGER",     "memory REAL",            "run_index INTEGER",
      "run_seed VARCHAR(24)"};
  log += fmt::format("{} properties for each run\n", properties.size());
  for (const std::string& p : properties) log += p + "\n";
  log += fmt::format("{} runs\n", runs.size());
  for (const RunRecord& r : runs) {
    const auto& names = StatusNames();
    auto it = std::find(names.begin(), names.end(), r.status);
    if (it == names.end()) it = std::find(names.begin(), names.end(), "failure");
    const PlanStatistics s = r.stats.value_or(PlanStatistics());
    auto stat = [&](auto v) { return r.stats ? fmt::format("{}", v) : std::string(); };
    log += fmt::format("{}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; \n",
                       r.time_s, r.solved() ? 1 : 0, it - names.begin(), stat(s.nodes),
                       stat(s.edges), stat(s.components), stat(s.regrasps),
                       stat(s.regrasps_before_minimisation), stat(s.counters.ik_solves),
                       stat(s.counters.fc_tests), stat(s.counters.collision_checks),
                       stat(s.path_length), stat(s.samples), r.max_rss_mb, r.run, r.seed);
  }
  log += ".\n";
  return log;
}

std::vector<std::string> WriteReports(const std::filesystem::path& dir,
                                      const std::vector<RunRecord>& records) {
  std::vector<std::string> warnings;
  std::filesystem::create_directories(dir / "ompl");
  std::filesystem::create_directories(dir / "plots");
  WriteText(dir / "summary.md", SummaryMarkdown(records));

  std::map<std::string, std::vector<RunRecord>> by_experiment;
  for (const RunRecord& r : records) by_experiment[r.experiment].push_back(r);
  for (const auto& [name, runs] : by_experiment) {
    WriteText(dir / "ompl" / (name + ".log"), OmplBenchmarkLog(runs));
  }

  const bool have_gnuplot = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
  if (!have_gnuplot) warnings.push_back("gnuplot not found: plots/*.svg not drawn (data and "
                                        "scripts written)");
  // Writes plots/PROBLEM_KIND.{dat,gp} and draws the SVG.
  auto write_plot = [&](const std::string& problem, const std::string& kind,
                        const std::string& data, const std::string& script) {
    WriteText(dir / "plots" / (problem + "_" + kind + ".dat"), data);
    WriteText(dir / "plots" / (problem + "_" + kind + ".gp"), script);
    if (!have_gnuplot) return;
    const std::string gp = problem + "_" + kind + ".gp";
    const std::string command = fmt::format("cd {} && gnuplot {} > /dev/null 2>&1",
                                            ShellQuote((dir / "plots").string()), ShellQuote(gp));
    if (std::system(command.c_str()) != 0) {
      warnings.push_back(fmt::format("gnuplot failed on plots/{}", gp));
    }
  };
  for (const std::string& problem : Problems(records)) {
    std::string times_data, times_plot, regrasps_data, regrasps_plot;
    int block = 0;
    for (const auto& [name, runs] : by_experiment) {
      if (runs.front().problem != problem) continue;
      std::vector<double> times;
      std::string regrasps;
      for (const RunRecord& r : runs) {
        if (!r.solved()) continue;
        times.push_back(std::max(r.time_s, 1e-3));
        if (r.stats) regrasps += fmt::format("{} {}\n", r.run, r.stats->regrasps);
      }
      if (times.empty()) continue;
      std::sort(times.begin(), times.end());
      times_data += fmt::format("# {}: time (s), fraction of {} runs solved by then\n", name,
                                runs.size());
      for (std::size_t k = 0; k < times.size(); ++k) {
        times_data +=
            fmt::format("{} {}\n", times[k], (k + 1.0) / static_cast<double>(runs.size()));
      }
      times_data += "\n\n";
      regrasps_data += fmt::format("# {}: run, regrasps of its plan (solved runs)\n{}\n\n", name,
                                   regrasps);
      const std::string label = runs.front().params == "default"
                                    ? runs.front().planner
                                    : runs.front().planner + " (" + runs.front().params + ")";
      const char* separator = block == 0 ? "plot " : ", \\\n     ";
      times_plot += fmt::format("{}'{}_times.dat' index {} using 1:2 with steps lw 2 title '{} "
                                "({}/{} solved)'",
                                separator, problem, block, label, times.size(), runs.size());
      regrasps_plot += fmt::format("{}'{}_regrasps.dat' index {} using 1:2 with points pt 7 "
                                   "ps 0.6 title '{}'",
                                   separator, problem, block, label);
      ++block;
    }
    if (block == 0) continue;  // nothing solved: nothing to draw
    write_plot(problem, "times", times_data,
               fmt::format("# Cumulative distribution of the resolution time (dexplan bench)\n"
                           "set terminal svg size 720,460 dynamic font 'Helvetica,12' "
                           "background rgb 'white'\n"
                           "set output '{0}_times.svg'\n"
                           "set title '{0}: fraction of the runs solved within a time' "
                           "noenhanced\n"
                           "set xlabel 'resolution time (s, log scale)'\n"
                           "set ylabel 'fraction of runs solved'\n"
                           "set logscale x\nset yrange [0:1.02]\nset grid\n"
                           "set key bottom right noenhanced\n"
                           "{1}\n",
                           problem, times_plot));
    write_plot(problem, "regrasps", regrasps_data,
               fmt::format("# Regrasps of every solved run's plan (dexplan bench)\n"
                           "set terminal svg size 720,460 dynamic font 'Helvetica,12' "
                           "background rgb 'white'\n"
                           "set output '{0}_regrasps.svg'\n"
                           "set title '{0}: regrasps per run' noenhanced\n"
                           "set xlabel 'run'\nset ylabel 'regrasps of the plan'\n"
                           "set yrange [0:*]\nset grid\nset key top right noenhanced\n"
                           "{1}\n",
                           problem, regrasps_plot));
  }
  return warnings;
}

}  // namespace dexplan
