// SPDX-License-Identifier: BSD-3-Clause
// Python bindings of grasp quality: one grasp, a batch from numpy arrays, primitive wrenches.
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "core/errors.h"
#include "grasp/force_closure.h"
#include "grasp/grasp_io.h"
#include "grasp/quality.h"
#include "grasp/wrench.h"
#include "python/bindings.h"

namespace dexplan::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The contact model and scale arguments shared by every grasp of a call.
struct ModelArgs {
  std::string model = "pcwf";
  double mu = 0.8;
  int edges = 8;
  double gamma = 0.0;
  std::optional<double> rho;
  std::optional<Eigen::Vector3d> center;
};

// What to compute: the LP alone (force closure, d*, rank) or also the qhull measures.
struct Measures {
  bool hull = true;
  bool eps_linf = false;
};

// One grasp's spec and scale from k rows of points and normals, with the checks of contacts
// files and CSV rows (MakeGraspSpec, ResolveWrenchScale); `where` names the grasp.
std::pair<GraspSpec, WrenchScale> SpecOf(const double* points, const double* normals, int k,
                                         const ModelArgs& args, const std::string& where) {
  GraspInput input;
  std::vector<Eigen::Vector3d> n(k);
  for (int i = 0; i < k; ++i) {
    input.points.emplace_back(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    n[i] = Eigen::Vector3d(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    if (!input.points.back().allFinite() || !n[i].allFinite()) {
      throw InputError(fmt::format("{}: contact {}: expected finite points and normals", where, i));
    }
  }
  input.normals = std::move(n);
  input.model = args.model;
  input.mu = args.mu;
  input.edges = args.edges;
  if (args.model == "sfc" || args.gamma != 0.0) input.gamma = args.gamma;
  input.rho = args.rho;
  input.center = args.center;
  GraspSpec spec = MakeGraspSpec(input, NormalSource::kFile, [&](const std::string& key) {
    return fmt::format("{}: {}", where, key);
  });
  const WrenchScale scale = ResolveWrenchScale(spec, nullptr, where);
  return {std::move(spec), scale};
}

// One grasp's measures, as QualityResult (d* and the hull measures 0 when not force closure).
QualityResult Evaluate(const GraspSpec& spec, const WrenchScale& scale, const Measures& measures,
                       ForceClosureWorkspace* workspace, const std::string& where) {
  if (measures.hull) {
    QualityOptions options;
    options.compute_eps_linf = measures.eps_linf;
    return EvaluateGraspQuality(spec.contacts, spec.model, scale, options, where);
  }
  QualityResult q;
  q.test = TestForceClosure(spec.contacts, spec.model, scale, workspace);
  q.status = q.test.status == SolverStatus::kInfeasible ? SolverStatus::kSuccess : q.test.status;
  q.force_closure = q.test.force_closure;
  q.rank = q.test.rank;
  q.d_star = q.force_closure ? q.test.d_star : 0.0;
  q.rho = scale.rho;
  q.num_wrenches = q.test.num_wrenches;
  return q;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double EpsL1Of(const QualityResult& q, const Measures& m) { return m.hull ? q.eps_l1 : kNaN; }
double VolumeOf(const QualityResult& q, const Measures& m) { return m.hull ? q.volume : kNaN; }
double EpsLinfOf(const QualityResult& q, const Measures& m) {
  if (!m.hull || !m.eps_linf) return kNaN;
  return q.eps_linf_computed || !q.force_closure ? q.eps_linf : kNaN;
}
std::string StatusOf(const QualityResult& q) {
  return q.status == SolverStatus::kSuccess ? "ok" : std::string(ToString(q.status));
}

DoubleArray ContactArray(py::handle value, const char* name) {
  auto a = DoubleArray::ensure(value);
  if (!a) throw py::type_error(fmt::format("{}: expected an array of numbers", name));
  return a;
}

std::string Shape(const py::array& a) {
  std::string s;
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return "(" + s + (a.ndim() == 1 ? ",)" : ")");
}

ModelArgs MakeModelArgs(const std::string& model, double mu, int edges, double gamma,
                        std::optional<double> rho, std::optional<Eigen::Vector3d> center) {
  ModelArgs args{model, mu, edges, gamma, rho, center};
  // Checked once here, with the keyword names; MakeGraspSpec repeats these checks per grasp.
  ParseContactModelName(model, "model");
  if (!(mu >= 0.0) || !std::isfinite(mu)) {
    throw InputError(fmt::format("mu: expected a finite number >= 0, got {}", mu));
  }
  if (edges < 3) throw InputError(fmt::format("edges: expected an integer >= 3, got {}", edges));
  if (!(gamma >= 0.0) || !std::isfinite(gamma)) {
    throw InputError(fmt::format("gamma: expected a finite number >= 0 (m), got {}", gamma));
  }
  if (gamma != 0.0 && model != "sfc") throw InputError("gamma: only used with model 'sfc'");
  if (rho && (!(*rho > 0.0) || !std::isfinite(*rho))) {
    throw InputError(fmt::format("rho: expected a finite number > 0 (m), got {}", *rho));
  }
  if (center && !center->allFinite()) throw InputError("center: expected a finite point");
  return args;
}

py::dict QualityOne(py::handle points_arg, py::handle normals_arg, const ModelArgs& args,
                    const Measures& measures) {
  const DoubleArray points = ContactArray(points_arg, "points");
  const DoubleArray normals = ContactArray(normals_arg, "normals");
  if (points.ndim() != 2 || points.shape(1) != 3 || points.shape(0) < 1) {
    throw py::value_error("points: expected shape (k, 3) with k >= 1, got " + Shape(points));
  }
  if (normals.ndim() != 2 || normals.shape(0) != points.shape(0) || normals.shape(1) != 3) {
    throw py::value_error(fmt::format("normals: expected shape ({}, 3) like points, got {}",
                                      points.shape(0), Shape(normals)));
  }
  QualityResult q;
  {
    py::gil_scoped_release release;
    const auto [spec, scale] = SpecOf(points.data(), normals.data(),
                                      static_cast<int>(points.shape(0)), args, "the grasp");
    ForceClosureWorkspace workspace;
    q = Evaluate(spec, scale, measures, &workspace, "the grasp");
  }
  py::dict d;
  d["force_closure"] = q.force_closure;
  d["rank"] = q.rank;
  d["d_star"] = q.d_star;
  d["eps_l1"] = EpsL1Of(q, measures);
  d["eps_linf"] = EpsLinfOf(q, measures);
  d["volume"] = VolumeOf(q, measures);
  d["rho"] = q.rho;
  d["status"] = StatusOf(q);
  d["message"] = q.message;
  return d;
}

py::dict QualityBatch(py::handle points_arg, py::handle normals_arg, const ModelArgs& args,
                      const Measures& measures, int threads) {
  const DoubleArray points = ContactArray(points_arg, "points");
  const DoubleArray normals = ContactArray(normals_arg, "normals");
  if (points.ndim() != 3 || points.shape(2) != 3 || points.shape(1) < 1) {
    throw py::value_error("points: expected shape (B, k, 3) with k >= 1, got " + Shape(points));
  }
  if (normals.ndim() != 3 || normals.shape(0) != points.shape(0) ||
      normals.shape(1) != points.shape(1) || normals.shape(2) != 3) {
    throw py::value_error(fmt::format("normals: expected shape ({}, {}, 3) like points, got {}",
                                      points.shape(0), points.shape(1), Shape(normals)));
  }
  if (threads < 1) throw InputError(fmt::format("threads: expected >= 1, got {}", threads));
  const auto B = static_cast<std::size_t>(points.shape(0));
  const int k = static_cast<int>(points.shape(1));
  std::vector<QualityResult> results(B);
  {
    py::gil_scoped_release release;
    // Every grasp is checked before any is evaluated: bad input raises without partial work.
    std::vector<std::pair<GraspSpec, WrenchScale>> specs;
    specs.reserve(B);
    for (std::size_t b = 0; b < B; ++b) {
      specs.push_back(SpecOf(points.data() + b * 3 * k, normals.data() + b * 3 * k, k, args,
                             fmt::format("grasp {}", b)));
    }
    // Contiguous blocks, one per thread, each with its own workspace: every grasp's result
    // is the same whatever the thread count.
    const std::size_t num_threads =
        std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(B, 1));
    std::vector<std::exception_ptr> errors(num_threads);
    auto work = [&](std::size_t t) {
      try {
        ForceClosureWorkspace workspace;
        const std::size_t begin = B * t / num_threads;
        const std::size_t end = B * (t + 1) / num_threads;
        for (std::size_t b = begin; b < end; ++b) {
          results[b] = Evaluate(specs[b].first, specs[b].second, measures, &workspace,
                                fmt::format("grasp {}", b));
        }
      } catch (...) {
        errors[t] = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    try {
      for (std::size_t t = 1; t < num_threads; ++t) pool.emplace_back(work, t);
    } catch (...) {  // a thread could not start: let the started ones finish first
      for (std::thread& th : pool) th.join();
      throw;
    }
    work(0);
    for (std::thread& th : pool) th.join();
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
  }
  const auto n = static_cast<py::ssize_t>(B);
  py::array_t<bool> fc(n);
  py::array_t<int> rank(n);
  py::array_t<double> d_star(n), eps_l1(n), eps_linf(n), volume(n), rho(n);
  py::list status;
  for (std::size_t b = 0; b < B; ++b) {
    const QualityResult& q = results[b];
    fc.mutable_data()[b] = q.force_closure;
    rank.mutable_data()[b] = q.rank;
    d_star.mutable_data()[b] = q.d_star;
    eps_l1.mutable_data()[b] = EpsL1Of(q, measures);
    eps_linf.mutable_data()[b] = EpsLinfOf(q, measures);
    volume.mutable_data()[b] = VolumeOf(q, measures);
    rho.mutable_data()[b] = q.rho;
    status.append(StatusOf(q));
  }
  py::dict d;
  d["force_closure"] = fc;
  d["rank"] = rank;
  d["d_star"] = d_star;
  d["eps_l1"] = eps_l1;
  d["eps_linf"] = eps_linf;
  d["volume"] = volume;
  d["rho"] = rho;
  d["status"] = status;
  return d;
}

py::array_t<double> PrimitiveWrenches(py::handle points_arg, py::handle normals_arg,
                                      const ModelArgs& args) {
  const DoubleArray points = ContactArray(points_arg, "points");
  const DoubleArray normals = ContactArray(normals_arg, "normals");
  if (points.ndim() != 2 || points.shape(1) != 3 || points.shape(0) < 1 ||
      normals.ndim() != 2 || normals.shape(0) != points.shape(0) || normals.shape(1) != 3) {
    throw py::value_error(fmt::format("points, normals: expected two (k, 3) arrays, got {} and {}",
                                      Shape(points), Shape(normals)));
  }
  const auto [spec, scale] = SpecOf(points.data(), normals.data(),
                                    static_cast<int>(points.shape(0)), args, "the grasp");
  const WrenchMatrix W = GraspWrenchMatrix(spec.contacts, spec.model, scale, "the grasp");
  py::array_t<double> a({py::ssize_t{6}, static_cast<py::ssize_t>(W.cols())});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 6; ++i) {
    for (Eigen::Index j = 0; j < W.cols(); ++j) r(i, j) = W(i, j);
  }
  return a;
}

}  // namespace

void BindQuality(py::module_& m) {
  const char* kModelDoc =
      " mu: friction coefficient; edges: friction cone edges (>= 3); model: 'pcwf' (point "
      "contact with friction), 'sfc' (soft finger, torsional friction gamma in m) or "
      "'frictionless'; rho: torque scale (m) and center: torque reference point, by default "
      "the origin and the largest distance from it to a contact (as `dexplan quality` without "
      "an object).";
  m.def(
      "quality",
      [](py::handle points, py::handle normals, double mu, int edges, const std::string& model,
         double gamma, std::optional<double> rho, std::optional<Eigen::Vector3d> center,
         bool hull, bool eps_linf) {
        return QualityOne(points, normals, MakeModelArgs(model, mu, edges, gamma, rho, center),
                          Measures{hull, eps_linf});
      },
      py::arg("points"), py::arg("normals"), py::kw_only(), py::arg("mu") = 0.8,
      py::arg("edges") = 8, py::arg("model") = "pcwf", py::arg("gamma") = 0.0,
      py::arg("rho") = py::none(), py::arg("center") = py::none(), py::arg("hull") = true,
      py::arg("eps_linf") = false,
      (std::string("Force closure and quality of one grasp: points (k, 3) and unit inward "
                   "normals (k, 3), object frame. Returns {'force_closure', 'rank', 'd_star', "
                   "'eps_l1', 'eps_linf', 'volume', 'rho', 'status', 'message'}; d_star and "
                   "the hull measures are 0 for a grasp that is not force closure, NaN when not "
                   "computed (hull=False: the LP alone; eps_linf=False).") +
       kModelDoc)
          .c_str());
  m.def(
      "quality_batch",
      [](py::handle points, py::handle normals, double mu, int edges, const std::string& model,
         double gamma, std::optional<double> rho, std::optional<Eigen::Vector3d> center,
         bool hull, bool eps_linf, int threads) {
        return QualityBatch(points, normals, MakeModelArgs(model, mu, edges, gamma, rho, center),
                            Measures{hull, eps_linf}, threads);
      },
      py::arg("points"), py::arg("normals"), py::kw_only(), py::arg("mu") = 0.8,
      py::arg("edges") = 8, py::arg("model") = "pcwf", py::arg("gamma") = 0.0,
      py::arg("rho") = py::none(), py::arg("center") = py::none(), py::arg("hull") = true,
      py::arg("eps_linf") = false, py::arg("threads") = 1,
      (std::string("quality() of B grasps at once: points and normals (B, k, 3). Returns a "
                   "dict of arrays (B,): 'force_closure' (bool), 'rank' (int), 'd_star', "
                   "'eps_l1', 'eps_linf', 'volume', 'rho', and 'status' (a list of str). "
                   "Releases the GIL; threads > 1 splits the batch (the same results). Every "
                   "grasp is checked first: InputError names the first bad one.") +
       kModelDoc)
          .c_str());
  m.def(
      "primitive_wrenches",
      [](py::handle points, py::handle normals, double mu, int edges, const std::string& model,
         double gamma, std::optional<double> rho, std::optional<Eigen::Vector3d> center) {
        return PrimitiveWrenches(points, normals,
                                 MakeModelArgs(model, mu, edges, gamma, rho, center));
      },
      py::arg("points"), py::arg("normals"), py::kw_only(), py::arg("mu") = 0.8,
      py::arg("edges") = 8, py::arg("model") = "pcwf", py::arg("gamma") = 0.0,
      py::arg("rho") = py::none(), py::arg("center") = py::none(),
      (std::string("The grasp's primitive wrenches W (6, N): columns [f; (p - c) x f / rho] of "
                   "the friction cone edges (force closure: the origin strictly inside their "
                   "convex hull, rank 6).") +
       kModelDoc)
          .c_str());
}

}  // namespace dexplan::python
