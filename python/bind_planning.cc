// SPDX-License-Identifier: BSD-3-Clause
// Python bindings of planning: Planner, Result, Plan, validate_plan, the viewer.
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/config_node.h"
#include "core/errors.h"
#include "planning/plan_validator.h"
#include "planning/planner.h"
#include "planning/planner_options_io.h"
#include "python/bindings.h"
#include "viewer/plan_viewer.h"

namespace dexplan::python {
namespace {

// Planner options from a dict and keyword arguments (the options YAML's keys,
// docs/bench-format.md): written as YAML and read by the same reader as option files, so
// keys, ranges and messages are the files'. A key in both is an error.
DmpPlannerOptions OptionsFrom(const py::object& options, const py::kwargs& kwargs) {
  py::dict merged;
  if (!options.is_none()) {
    if (!py::isinstance<py::dict>(options)) {
      throw py::type_error("options: expected a dict of planner options (or None)");
    }
    for (auto [k, v] : py::reinterpret_borrow<py::dict>(options)) merged[k] = v;
  }
  for (auto [k, v] : kwargs) {
    if (merged.contains(k)) {
      throw InputError(fmt::format("options: '{}' given both in options and as a keyword",
                                   k.cast<std::string>()));
    }
    merged[k] = v;
  }
  if (merged.empty()) return DmpPlannerOptions{};
  const std::string yaml = PythonToYaml(merged, "options");
  return ReadDmpPlannerOptions(ConfigNode::LoadString(yaml, "<options>"));
}

struct PyResult {
  std::shared_ptr<const Problem> problem;
  PlanResult result;
};

// Ipopt 3.11 with the sequential MUMPS is not safe to call from two threads at once, even
// from two planners (process-wide Fortran module state; two concurrent queries crash in
// MUMPS). Every query of the module holds this lock, so queries from several Python threads
// run one at a time; planners are made and freed under it too.
//
// While a query holds it, Python code runs on the same thread (the progress callback,
// signal handlers): if that code frees the last reference to a planner, the planner is
// kept in `deferred` and freed when the query lets go of the lock; if it makes or solves
// a planner, RuntimeError (the lock is not recursive).
struct SolverLockState {
  std::timed_mutex mutex;
  std::atomic<std::thread::id> owner{};
  std::vector<std::unique_ptr<Planner>> deferred;  // guarded by `mutex`
};

SolverLockState& SolverLock() {
  static SolverLockState state;
  return state;
}

// How often a running query checks for Python signals (Ctrl-C): each check takes the GIL.
constexpr std::chrono::milliseconds kSignalPollInterval{50};

// SolverLock() held by this thread; frees the deferred planners, then unlocks.
class SolverLockGuard {
 public:
  SolverLockGuard() = default;
  SolverLockGuard(const SolverLockGuard&) = delete;
  SolverLockGuard& operator=(const SolverLockGuard&) = delete;
  ~SolverLockGuard() {
    SolverLockState& state = SolverLock();
    state.deferred.clear();
    state.owner = std::thread::id{};
    state.mutex.unlock();
  }
};

// Takes SolverLock() without the GIL (the thread that holds the lock may need it for its
// progress callback). While it waits, Python signals are checked as in a query: Ctrl-C
// raises KeyboardInterrupt.
std::unique_ptr<SolverLockGuard> LockSolvers() {
  SolverLockState& state = SolverLock();
  if (state.owner == std::this_thread::get_id()) {
    throw std::runtime_error(
        "dexplan: a planner cannot be made or solved while this thread's query runs (from "
        "its progress callback or a signal handler)");
  }
  while (true) {
    {
      py::gil_scoped_release release;
      if (state.mutex.try_lock_for(kSignalPollInterval)) break;
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  state.owner = std::this_thread::get_id();
  return std::make_unique<SolverLockGuard>();
}

// A planner and what it was made from; Solve() runs with the GIL released. Made, solved and
// destroyed under SolverLock(): each of these touches MUMPS.
struct PyPlanner {
  std::shared_ptr<const Problem> problem;
  std::string name;
  std::uint64_t seed = 0;
  DmpPlannerOptions options;
  std::unique_ptr<Planner> planner;

  PyPlanner() = default;
  PyPlanner(const PyPlanner&) = delete;
  PyPlanner& operator=(const PyPlanner&) = delete;
  ~PyPlanner() {
    if (!planner) return;
    SolverLockState& state = SolverLock();
    if (state.owner == std::this_thread::get_id()) {
      state.deferred.push_back(std::move(planner));  // freed when the query ends
      return;
    }
    if (PyGILState_Check() != 0) {
      py::gil_scoped_release release;  // a solving thread may need the GIL to finish
      state.mutex.lock();
    } else {
      state.mutex.lock();
    }
    planner.reset();
    state.mutex.unlock();
  }
};

PyResult Solve(PyPlanner& p, double time_limit, double optimise_time,
               std::optional<int> optimise_rounds, const py::object& progress,
               double progress_interval) {
  if (!(time_limit > 0.0) || !std::isfinite(time_limit)) {
    throw InputError(fmt::format("time_limit: expected a positive number of seconds, got {}",
                                 time_limit));
  }
  if (!(optimise_time >= 0.0) || !std::isfinite(optimise_time)) {
    throw InputError(fmt::format("optimise_time: expected a number of seconds >= 0, got {}",
                                 optimise_time));
  }
  if (optimise_rounds && *optimise_rounds < 0) {
    throw InputError(
        fmt::format("optimise_rounds: expected a count >= 0, got {}", *optimise_rounds));
  }
  if (!(progress_interval > 0.0) || !std::isfinite(progress_interval)) {
    throw InputError(fmt::format("progress_interval: expected a positive number of seconds, "
                                 "got {}", progress_interval));
  }
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) {
    throw py::type_error("progress: expected a callable taking a dict (or None)");
  }
  Termination termination;
  termination.time_limit = time_limit;
  termination.optimise_time = optimise_time;
  termination.max_optimise_rounds = optimise_rounds.value_or(std::numeric_limits<int>::max());
  termination.progress_interval = progress_interval;
  // Ctrl-C: Python's handler only sets a flag while C++ runs; PyErr_CheckSignals() runs it
  // (raising KeyboardInterrupt) and the query stops as interrupted.
  // The first Python exception of the query (a signal handler's or the progress
  // callback's), fetched at once so that no Python code runs with it pending; raised when
  // the query has stopped.
  std::optional<py::error_already_set> error;
  auto last_poll = std::chrono::steady_clock::now();
  termination.stop_when = [&] {
    if (error) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_poll < kSignalPollInterval) return false;
    last_poll = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) error.emplace();
    return error.has_value();
  };
  if (!progress.is_none()) {
    termination.progress = [&](const PlannerProgress& pp) {
      py::gil_scoped_acquire gil;
      if (error) return;
      py::dict d;
      d["elapsed"] = pp.elapsed;
      d["nodes"] = pp.nodes;
      d["edges"] = pp.edges;
      d["components"] = pp.components;
      try {
        progress(d);
      } catch (py::error_already_set& e) {
        error = std::move(e);  // stops the query; raised below
      }
    };
  }
  PyResult out{p.problem, {}};
  {
    const std::unique_ptr<SolverLockGuard> lock = LockSolvers();
    py::gil_scoped_release release;
    out.result = p.planner->Solve(termination);
  }
  if (error) throw std::move(*error);
  return out;
}

std::shared_ptr<PyPlanner> MakePyPlanner(std::shared_ptr<const Problem> problem,
                                         const std::string& name, std::uint64_t seed,
                                         const py::object& options, const py::kwargs& kwargs) {
  auto p = std::make_shared<PyPlanner>();
  p->problem = std::move(problem);
  p->name = name;
  p->seed = seed;
  p->options = OptionsFrom(options, kwargs);
  const std::unique_ptr<SolverLockGuard> lock = LockSolvers();  // it sets up Ipopt solvers
  p->planner = MakePlanner(name, *p->problem, p->options, seed);
  return p;
}

py::dict StepDict(const HandModel& hand, const PlanStep& step) {
  py::dict d;
  d["type"] = std::string(ToString(step.type));
  py::dict contacts;
  for (std::size_t f = 0; f < step.contacts.size(); ++f) {
    if (step.contacts[f]) contacts[py::str(hand.finger(static_cast<int>(f)).name)] = ContactDict(*step.contacts[f]);
  }
  d["contacts"] = contacts;
  if (step.type == PlanStep::Type::kRegrasp) {
    d["finger"] = hand.finger(step.finger).name;
    d["from"] = ContactDict(step.from);
    d["to"] = ContactDict(step.to);
  } else {
    d["finger"] = py::none();
  }
  d["num_waypoints"] = static_cast<int>(step.waypoints.size());
  return d;
}

int TotalWaypoints(const Plan& plan) {
  int n = 0;
  for (const PlanStep& s : plan.steps) n += static_cast<int>(s.waypoints.size());
  return n;
}

PlanJsonOptions JsonOptions(bool timings) {
  PlanJsonOptions o;
  o.timings = timings;
  return o;
}

}  // namespace

void BindPlanning(py::module_& m) {
  m.def("planner_names", &PlannerNames, "The planners by name: 'dmp' and 'classic'.");
  m.def(
      "default_options",
      [](const py::object& options, const py::kwargs& kwargs) {
        return YamlToPython(WriteDmpPlannerOptions(OptionsFrom(options, kwargs)));
      },
      py::arg("options") = py::none(),
      "Every planner option as a nested dict with its default, or its value in options / "
      "the keyword arguments (as `dexplan plan --print-options`).");

  py::class_<PyPlan, std::shared_ptr<PyPlan>> plan(
      m, "Plan",
      "A manipulation plan: transfer and regrasp steps, each a list of waypoints (object pose "
      "and joints). The arrays concatenate every step's waypoints.");
  py::class_<PyResult> result(m, "Result", "The outcome of a planning query.");
  py::class_<PyPlanner, std::shared_ptr<PyPlanner>> planner(
      m, "Planner",
      "A planner for one problem. solve() may be called more than once; each call is a fresh "
      "query with the same seed.");

  planner
      .def(py::init(&MakePyPlanner), py::arg("problem").none(false), py::arg("planner") = "dmp",
           py::arg("seed") = 1, py::arg("options") = py::none(),
           "planner: 'dmp' or 'classic'; seed fixes every random choice; options (a dict) and "
           "keyword arguments are planner options (docs/bench-format.md, 'Planner options').")
      .def_property_readonly("name", [](const PyPlanner& p) { return p.name; })
      .def_property_readonly("seed", [](const PyPlanner& p) { return p.seed; })
      .def_property_readonly("problem", [](const PyPlanner& p) {
        return std::const_pointer_cast<Problem>(p.problem);
      })
      .def_property_readonly("options", [](const PyPlanner& p) {
        return YamlToPython(WriteDmpPlannerOptions(p.options));
      })
      .def("solve", &Solve, py::kw_only(), py::arg("time_limit") = 60.0,
           py::arg("optimise_time") = 0.0, py::arg("optimise_rounds") = py::none(),
           py::arg("progress") = py::none(), py::arg("progress_interval") = 1.0,
           "Plans from the start to the goal. Releases the GIL; Ctrl-C raises "
           "KeyboardInterrupt. time_limit: s for the whole query; optimise_time: s to go on "
           "improving after the first plan; optimise_rounds: at most this many rounds of it; "
           "progress: called with {'elapsed', 'nodes', 'edges', 'components'} about every "
           "progress_interval seconds while the graph is built; an exception it raises stops "
           "the query and propagates.");

  result.def_property_readonly("status", [](const PyResult& r) { return std::string(ToString(r.result.status)); },
                               "'solved', 'timeout', 'invalid_start', ... (docs/plan-format.md).")
      .def_property_readonly("solved", [](const PyResult& r) { return r.result.solved(); })
      .def_property_readonly("message", [](const PyResult& r) { return r.result.message; })
      .def_property_readonly("statistics",
                             [](const PyResult& r) {
                               return JsonToPython(PlanStatisticsToJson(r.result.stats));
                             },
                             "The query's statistics as a dict (the plan file's 'statistics').")
      .def_property_readonly("plan",
                             [](const PyResult& r) -> py::object {
                               if (!r.result.plan) return py::none();
                               return py::cast(std::make_shared<PyPlan>(PyPlan{r.problem, *r.result.plan}));
                             },
                             "The plan when solved, else None.")
      .def("report", [](const PyResult& r) { return r.result.BriefReport(); },
           "The paragraph `dexplan plan` prints.")
      .def("__bool__", [](const PyResult& r) { return r.result.solved(); })
      .def("__repr__", [](const PyResult& r) {
        return fmt::format("<dexplan.Result {}{}>", ToString(r.result.status),
                           r.result.plan ? fmt::format(": {} steps, {} regrasps",
                                                       r.result.plan->steps.size(),
                                                       r.result.plan->num_regrasps())
                                         : std::string());
      });

  m.def(
      "plan",
      [](std::shared_ptr<Problem> problem, const std::string& name, std::uint64_t seed,
         double time_limit, double optimise_time, std::optional<int> optimise_rounds,
         const py::object& options, const py::kwargs& kwargs) {
        auto p = MakePyPlanner(problem, name, seed, options, kwargs);
        return Solve(*p, time_limit, optimise_time, optimise_rounds, py::none(), 1.0);
      },
      py::arg("problem").none(false), py::kw_only(), py::arg("planner") = "dmp",
      py::arg("seed") = 1, py::arg("time_limit") = 60.0, py::arg("optimise_time") = 0.0,
      py::arg("optimise_rounds") = py::none(), py::arg("options") = py::none(),
      "Planner(problem, planner, seed, options, **kwargs).solve(time_limit, optimise_time, "
      "optimise_rounds) in one call.");

  plan.def_property_readonly("problem", [](const PyPlan& p) { return std::const_pointer_cast<Problem>(p.problem); },
                             "The problem the plan was made or read for.")
      .def_property_readonly("problem_name", [](const PyPlan& p) { return p.plan.problem; })
      .def_property_readonly("planner", [](const PyPlan& p) { return p.plan.planner; })
      .def_property_readonly("seed", [](const PyPlan& p) { return p.plan.seed; })
      .def_property_readonly("num_steps", [](const PyPlan& p) { return p.plan.steps.size(); })
      .def_property_readonly("num_regrasps", [](const PyPlan& p) { return p.plan.num_regrasps(); })
      .def_property_readonly("num_waypoints", [](const PyPlan& p) { return TotalWaypoints(p.plan); })
      .def_property_readonly("statistics", [](const PyPlan& p) {
        return JsonToPython(PlanStatisticsToJson(p.plan.stats));
      })
      .def_property_readonly(
          "object_poses",
          [](const PyPlan& p) {
            py::array_t<double> a({static_cast<py::ssize_t>(TotalWaypoints(p.plan)), py::ssize_t{4}, py::ssize_t{4}});
            double* out = a.mutable_data();
            for (const PlanStep& s : p.plan.steps) {
              for (const PlanWaypoint& w : s.waypoints) {
                for (int r = 0; r < 4; ++r) {
                  for (int c = 0; c < 4; ++c) *out++ = w.X_WO.matrix()(r, c);
                }
              }
            }
            return a;
          },
          "The object pose X_WO at every waypoint: (N, 4, 4).")
      .def_property_readonly(
          "joints",
          [](const PyPlan& p) {
            const HandModel& hand = p.problem->hand;
            const auto N = static_cast<py::ssize_t>(TotalWaypoints(p.plan));
            py::list fingers;
            for (int f = 0; f < hand.num_fingers(); ++f) {
              const int n = hand.num_joints(f);
              py::array_t<double> a({N, static_cast<py::ssize_t>(n)});
              double* out = a.mutable_data();
              for (const PlanStep& s : p.plan.steps) {
                for (const PlanWaypoint& w : s.waypoints) {
                  for (int j = 0; j < n; ++j) *out++ = w.q[f](j);
                }
              }
              fingers.append(a);
            }
            return fingers;
          },
          "The joints (rad) at every waypoint, one (N, dof) array per finger.")
      .def_property_readonly(
          "step_starts",
          [](const PyPlan& p) {
            py::array_t<int> a(static_cast<py::ssize_t>(p.plan.steps.size() + 1));
            int* out = a.mutable_data();
            int n = 0;
            for (const PlanStep& s : p.plan.steps) {
              *out++ = n;
              n += static_cast<int>(s.waypoints.size());
            }
            *out = n;
            return a;
          },
          "Step boundaries, (num_steps + 1,): step i is rows step_starts[i]:step_starts[i+1] of "
          "the arrays (a step's last waypoint and the next step's first are the same state).")
      .def_property_readonly(
          "step_types",
          [](const PyPlan& p) {
            std::vector<std::string> types;
            for (const PlanStep& s : p.plan.steps) types.emplace_back(ToString(s.type));
            return types;
          },
          "'transfer' or 'regrasp' per step.")
      .def_property_readonly(
          "regrasp_fingers",
          [](const PyPlan& p) {
            py::array_t<int> a(static_cast<py::ssize_t>(p.plan.steps.size()));
            int* out = a.mutable_data();
            for (const PlanStep& s : p.plan.steps) *out++ = s.type == PlanStep::Type::kRegrasp ? s.finger : -1;
            return a;
          },
          "The relocating finger's index per step; -1 for transfers.")
      .def(
          "step",
          [](const PyPlan& p, int i) {
            if (i < 0) i += static_cast<int>(p.plan.steps.size());
            if (i < 0 || i >= static_cast<int>(p.plan.steps.size())) {
              throw py::index_error(fmt::format("step index out of range (plan has {} steps)",
                                                p.plan.steps.size()));
            }
            return StepDict(p.problem->hand, p.plan.steps[i]);
          },
          py::arg("index"),
          "Step i as a dict: 'type', 'contacts' ({finger: {'point', 'normal', 'face'}}, "
          "object frame), 'finger', 'from', 'to' (regrasps), 'num_waypoints'.")
      .def(
          "to_json",
          [](const PyPlan& p, bool timings) {
            return PlanToJson(p.plan, p.problem->hand, JsonOptions(timings));
          },
          py::kw_only(), py::arg("timings") = true,
          "The plan file's JSON (docs/plan-format.md); timings=False leaves the wall-clock "
          "times out (as `dexplan plan --no-timings`).")
      .def(
          "save",
          [](const PyPlan& p, const std::filesystem::path& path, bool timings) {
            SavePlan(p.plan, p.problem->hand, path, JsonOptions(timings));
          },
          py::arg("path"), py::kw_only(), py::arg("timings") = true)
      .def_static(
          "from_json",
          [](const std::string& text, std::shared_ptr<Problem> problem, const std::string& source) {
            return std::make_shared<PyPlan>(
                PyPlan{problem, PlanFromJson(text, problem->hand, source)});
          },
          py::arg("text"), py::arg("problem").none(false), py::arg("source") = "<string>",
          "Reads a plan's JSON for `problem` (its hand names the fingers). Raises InputError "
          "naming `source` and the JSON path of the first problem.")
      .def("__repr__", [](const PyPlan& p) {
        return fmt::format("<dexplan.Plan '{}' ({} seed {}): {} steps, {} regrasps>",
                           p.plan.problem, p.plan.planner, p.plan.seed, p.plan.steps.size(),
                           p.plan.num_regrasps());
      });

  m.def(
      "load_plan",
      [](const std::filesystem::path& path, std::shared_ptr<Problem> problem) {
        return std::make_shared<PyPlan>(PyPlan{problem, LoadPlan(path, problem->hand)});
      },
      py::arg("path"), py::arg("problem").none(false),
      "Reads a plan file written for `problem`.");

  py::class_<PlanValidationFailure>(m, "ValidationFailure", "One failed check of validate_plan.")
      .def_readonly("step", &PlanValidationFailure::step, "Step index, -1 for the whole plan.")
      .def_readonly("waypoint", &PlanValidationFailure::waypoint)
      .def_readonly("segment", &PlanValidationFailure::segment)
      .def_readonly("s", &PlanValidationFailure::s)
      .def_readonly("check", &PlanValidationFailure::check,
                    "'structure', 'start', 'goal', 'continuity', 'grasp', 'surface', "
                    "'force_closure', 'joint_limits', 'collision', 'contact', ...")
      .def_readonly("message", &PlanValidationFailure::message)
      .def_readonly("occurrences", &PlanValidationFailure::occurrences)
      .def("__str__", &PlanValidationFailure::Describe)
      .def("__repr__", [](const PlanValidationFailure& f) {
        return fmt::format("<dexplan.ValidationFailure {}>", f.Describe());
      });
  py::class_<PlanValidationReport>(m, "ValidationReport", "The outcome of validate_plan.")
      .def_readonly("passed", &PlanValidationReport::passed)
      .def_readonly("failures", &PlanValidationReport::failures)
      .def_readonly("steps", &PlanValidationReport::steps)
      .def_readonly("transfers", &PlanValidationReport::transfers)
      .def_readonly("regrasps", &PlanValidationReport::regrasps)
      .def_readonly("waypoints", &PlanValidationReport::waypoints)
      .def_readonly("samples", &PlanValidationReport::samples)
      .def_readonly("min_eps_l1", &PlanValidationReport::min_eps_l1)
      .def("__bool__", [](const PlanValidationReport& r) { return r.passed; })
      .def("__repr__", [](const PlanValidationReport& r) {
        return fmt::format("<dexplan.ValidationReport {}: {} failures, {} samples>",
                           r.passed ? "passed" : "failed", r.failures.size(), r.samples);
      });
  m.def(
      "validate_plan",
      [](std::shared_ptr<Problem> problem, const PyPlan& plan) {
        py::gil_scoped_release release;
        return ValidatePlan(*problem, plan.plan);
      },
      py::arg("problem").none(false), py::arg("plan").none(false),
      "Re-checks a plan against a problem, independently of the planner (as `dexplan "
      "validate`): every failure found, not only the first.");

  m.def(
      "plan_to_html",
      [](std::shared_ptr<Problem> problem, const PyPlan& plan, const py::object& path,
         int max_frames, double frame_rate) {
        ViewerOptions options;
        options.max_frames = max_frames;
        options.frame_rate = frame_rate;
        std::optional<std::filesystem::path> file;
        if (!path.is_none()) file = path.cast<std::filesystem::path>();
        std::string html;
        {
          py::gil_scoped_release release;
          const PlanScene scene = BuildPlanScene(*problem, plan.plan, options);
          html = PlanSceneToHtml(*problem, scene);
          if (file) WritePlanScene(*problem, scene, *file);
        }
        return html;
      },
      py::arg("problem").none(false), py::arg("plan").none(false), py::arg("path") = py::none(),
      py::kw_only(),
      py::arg("max_frames") = 2000, py::arg("frame_rate") = 30.0,
      "The plan viewer (docs/viewer.md): one self-contained HTML page, returned and, with "
      "path, written there.");
}

}  // namespace dexplan::python
