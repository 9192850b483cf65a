// SPDX-License-Identifier: BSD-3-Clause
#include "bench/bench_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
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

// The p-quantile of sorted values, interpolated linearly between order statistics (at
// p (n - 1)): the middle value or the mean of the middle two for p = 0.5. NaN when empty.
double Quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double at = p * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

// The min, mean and max of `v` into the three fields of a summary (NaN when empty).
void SetMinMeanMax(const std::vector<double>& v, double* min, double* mean, double* max) {
  const MinMeanMax s = Stats(v);
  *min = s.min;
  *mean = s.mean;
  *max = s.max;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return Quantile(v, 0.5);
}

// The solved runs whose plans' costs are known: a cost history, the first plan included
// (rows of an older dexplan have none).
bool HasCostHistory(const RunRecord& r) {
  return r.solved() && r.stats && !r.stats->cost_history.empty();
}

// The cost of the best plan the run had found by time t (s); none before its first plan.
std::optional<double> BestCostBy(const std::vector<CostPoint>& history, double t) {
  std::optional<double> best;
  for (const CostPoint& p : history) {
    if (p.time <= t) best = best ? std::min(*best, p.cost) : p.cost;
  }
  return best;
}

// True if some solved run of `problem` improved on its first plan, or had time to try: the
// problem gets a plot of the cost against time.
bool ShowsOptimisation(const std::vector<RunRecord>& records, const std::string& problem) {
  return std::any_of(records.begin(), records.end(), [&](const RunRecord& r) {
    return r.problem == problem && HasCostHistory(r) &&
           (r.optimise_time_s > 0.0 || r.stats->cost_history.size() > 1);
  });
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

// The label of an experiment within its problem's table or plot.
std::string MethodLabel(const std::string& planner, const std::string& params) {
  return params == "default" ? planner : planner + " (" + params + ")";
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
    std::vector<double> first_costs, final_costs, first_times;
    double time_all = 0.0;
    for (const RunRecord* r : runs) {
      ++s.runs;
      time_all += r->time_s;
      s.time_limit = std::max(s.time_limit, r->time_limit_s);
      s.optimise_time = std::max(s.optimise_time, r->optimise_time_s);
      if (HasCostHistory(*r)) {
        first_costs.push_back(r->stats->first_cost);
        final_costs.push_back(r->stats->final_cost);
        first_times.push_back(r->stats->first_cost_time);
      }
      if (r->solved()) {
        ++s.solved;
        if (!r->valid.empty()) ++s.validated;
        if (r->invalid()) ++s.invalid;
        times.push_back(r->time_s);
        if (r->stats) {
          nodes.push_back(r->stats->nodes);
          regrasps.push_back(r->stats->regrasps);
          if (r->shape_recorded) {
            rotation.push_back(r->stats->rotation_travelled * 180.0 / M_PI);
            start_goal.push_back(r->stats->start_goal_angle * 180.0 / M_PI);
            short_transfers.push_back(r->stats->short_transfers);
            bound.push_back(r->stats->regrasps_lower_bound);
          }
        }
      } else if (r->status == "timeout") {
        ++s.timeouts;
      } else if (r->status == "crash") {
        ++s.crashes;
      } else {
        ++s.other_failures;
      }
    }
    SetMinMeanMax(times, &s.time_min, &s.time_mean, &s.time_max);
    s.time_median = Median(times);
    s.time_mean_all = time_all / static_cast<double>(s.runs);
    SetMinMeanMax(nodes, &s.nodes_min, &s.nodes_mean, &s.nodes_max);
    SetMinMeanMax(regrasps, &s.regrasps_min, &s.regrasps_mean, &s.regrasps_max);
    SetMinMeanMax(rotation, &s.rotation_min, &s.rotation_mean, &s.rotation_max);
    s.start_goal_angle_mean = Stats(start_goal).mean;
    s.short_transfers_mean = Stats(short_transfers).mean;
    s.regrasps_lower_bound_mean = Stats(bound).mean;
    SetMinMeanMax(first_costs, &s.first_cost_min, &s.first_cost_mean, &s.first_cost_max);
    SetMinMeanMax(final_costs, &s.final_cost_min, &s.final_cost_mean, &s.final_cost_max);
    SetMinMeanMax(first_times, &s.first_time_min, &s.first_time_mean, &s.first_time_max);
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
      "of those re-checked. Plan cost is the cost the anytime improvement lowers (regrasps x "
      "`regrasp_weight` + object path length): of the first plan found and of the plan "
      "returned after `optimise_time` s more (the same plan without it), over the solved runs "
      "that recorded it; the time of the first plan is when the query found it.\n";
  for (const std::string& problem : Problems(records)) {
    std::vector<const ExperimentSummary*> cols;
    for (const ExperimentSummary& s : summaries) {
      if (s.problem == problem) cols.push_back(&s);
    }
    md += fmt::format("\n## Problem: {}\n\n", problem);
    std::string head = "| method |", rule = "| :--- |", sub = "| |";
    for (const ExperimentSummary* s : cols) {
      head += fmt::format(" {} | | |", MethodLabel(s->planner, s->params));
      rule += " ---: | ---: | ---: |";
      sub += " min | mean | max |";
    }
    md += head + "\n" + rule + "\n" + sub + "\n";
    std::string time = "| resolution time (s) |", first_time = "| time of the first plan (s) |",
                first_cost = "| first plan cost |", final_cost = "| final plan cost |",
                nodes = "| generated nodes |",
                regrasps = "| regrasps |", bound = "| regrasps, lower bound |",
                rotation = "| object rotation (deg) |", angle = "| start-goal angle (deg) |",
                short_transfers = "| transfers under 1 mm and 1 deg |", success = "| solved |";
    for (const ExperimentSummary* s : cols) {
      time += fmt::format(" {} | {} | {} |", Time(s->time_min), Time(s->time_mean),
                          Time(s->time_max));
      first_time += fmt::format(" {} | {} | {} |", Time(s->first_time_min),
                                Time(s->first_time_mean), Time(s->first_time_max));
      first_cost += fmt::format(" {} | {} | {} |", Count(s->first_cost_min, 2),
                                Count(s->first_cost_mean, 2), Count(s->first_cost_max, 2));
      final_cost += fmt::format(" {} | {} | {} |", Count(s->final_cost_min, 2),
                                Count(s->final_cost_mean, 2), Count(s->final_cost_max, 2));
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
    md += time + "\n" + first_time + "\n" + nodes + "\n" + regrasps + "\n" + bound + "\n" +
          first_cost + "\n" + final_cost + "\n" + rotation + "\n" + angle + "\n" +
          short_transfers + "\n" + success + "\n\n";
    md += "| experiment | runs | solved | valid plans | timeout | crash | other failures | "
          "median time (s) | mean time, all runs (s) | time limit (s) | optimise time (s) |\n";
    md += "| :--- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const ExperimentSummary* s : cols) {
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                        s->experiment, s->runs, s->solved, ValidPlans(*s), s->timeouts,
                        s->crashes, s->other_failures, Time(s->time_median),
                        Time(s->time_mean_all), Time(s->time_limit), Time(s->optimise_time));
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
    if (ShowsOptimisation(records, problem)) {
      md += fmt::format("![{0} cost of the best plan so far](plots/{0}_cost.svg)\n", problem);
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
  // The cost plot's grid: kCostGridPoints times from end / kCostGridPoints to `end`, the
  // last time any of the problem's runs with a cost history was still going.
  constexpr int kCostGridPoints = 100;
  for (const std::string& problem : Problems(records)) {
    std::string times_data, times_plot, regrasps_data, regrasps_plot, cost_data, cost_plot;
    int block = 0;
    int cost_block = 0;
    const bool optimised = ShowsOptimisation(records, problem);
    double cost_end = 0.0;
    for (const RunRecord& r : records) {
      if (r.problem != problem || !HasCostHistory(r)) continue;
      cost_end = std::max({cost_end, r.time_s, r.stats->cost_history.back().time});
    }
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
      const std::string label = MethodLabel(runs.front().planner, runs.front().params);
      const char* separator = block == 0 ? "plot " : ", \\\n     ";
      times_plot += fmt::format("{}'{}_times.dat' index {} using 1:2 with steps lw 2 title '{} "
                                "({}/{} solved)'",
                                separator, problem, block, label, times.size(), runs.size());
      regrasps_plot += fmt::format("{}'{}_regrasps.dat' index {} using 1:2 with points pt 7 "
                                   "ps 0.6 title '{}'",
                                   separator, problem, block, label);
      ++block;
      // The cost of the best plan found by each time of the grid, over the solved runs with
      // a cost history that had found one by then (the others are left out at that time).
      std::vector<const RunRecord*> costed;
      for (const RunRecord& r : runs) {
        if (HasCostHistory(r)) costed.push_back(&r);
      }
      if (!optimised || costed.empty()) continue;
      cost_data += fmt::format("# {}: time (s); median, 25 % and 75 % quantiles of the cost of "
                               "the best plan found by then; runs with a plan by then (of {} "
                               "solved)\n",
                               name, costed.size());
      for (int k = 1; k <= kCostGridPoints; ++k) {
        const double t = cost_end * k / kCostGridPoints;
        std::vector<double> costs;
        for (const RunRecord* r : costed) {
          if (const auto cost = BestCostBy(r->stats->cost_history, t)) costs.push_back(*cost);
        }
        if (costs.empty()) continue;
        std::sort(costs.begin(), costs.end());
        cost_data += fmt::format("{} {} {} {} {}\n", t, Quantile(costs, 0.5),
                                 Quantile(costs, 0.25), Quantile(costs, 0.75), costs.size());
      }
      cost_data += "\n\n";
      cost_plot += fmt::format("{0}'{1}_cost.dat' index {2} using 1:3:4 with filledcurves "
                               "lc {3} notitle, \\\n     '{1}_cost.dat' index {2} using 1:2 "
                               "with lines lw 2 lc {3} title '{4} ({5} solved)'",
                               cost_block == 0 ? "plot " : ", \\\n     ", problem, cost_block,
                               cost_block + 1, label, costed.size());
      ++cost_block;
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
    if (cost_block == 0) continue;
    write_plot(problem, "cost", cost_data,
               fmt::format("# Cost of the best plan found so far against time: median and "
                           "25-75 % band over each experiment's solved runs (dexplan bench)\n"
                           "set terminal svg size 720,460 dynamic font 'Helvetica,12' "
                           "background rgb 'white'\n"
                           "set output '{0}_cost.svg'\n"
                           "set title '{0}: cost of the best plan found so far' noenhanced\n"
                           "set xlabel 'time since the query started (s)'\n"
                           "set ylabel 'plan cost (regrasps x regrasp weight + path length)'\n"
                           "set xrange [0:*]\nset yrange [0:*]\nset offsets 0, 0, graph 0.05, 0\n"
                           "set grid\nset key bottom left noenhanced\n"
                           "set style fill transparent solid 0.2 noborder\n"
                           "{1}\n",
                           problem, cost_plot));
  }
  return warnings;
}

}  // namespace dexplan
