// SPDX-License-Identifier: BSD-3-Clause
// The independent plan validator. It deliberately re-implements its collision
// geometry and uses the qhull force-closure measure instead of the planner's LP, so that a
// bug in the planner's acceptance code cannot also hide the resulting bad plan.
#include "planning/plan_validator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/se3.h"
#include "grasp/quality.h"
#include "grasp/wrench.h"
#include "planning/validator_geometry.h"

namespace dexplan {

void PlanValidationOptions::Validate(const std::string& where) const {
  contact.Validate(where + ".contact");
  auto positive = [&](double value, const char* name) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw InputError(
          fmt::format("{}.{}: expected a finite number > 0, got {}", where, name, value));
    }
  };
  auto non_negative = [&](double value, const char* name) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      throw InputError(
          fmt::format("{}.{}: expected a finite number >= 0, got {}", where, name, value));
    }
  };
  non_negative(min_eps_l1, "min_eps_l1");
  positive(translation_step, "translation_step");
  positive(rotation_step, "rotation_step");
  positive(joint_step, "joint_step");
  if (threads < 1 || threads > 64) {
    throw InputError(
        fmt::format("{}.threads: expected an integer from 1 to 64, got {}", where, threads));
  }
  if (max_samples_per_segment < 1) {
    throw InputError(fmt::format("{}.max_samples_per_segment: expected an integer >= 1, got {}",
                                 where, max_samples_per_segment));
  }
  non_negative(limit_tolerance, "limit_tolerance");
  non_negative(waypoint_contact_tolerance, "waypoint_contact_tolerance");
  non_negative(interpolated_contact_tolerance, "interpolated_contact_tolerance");
  non_negative(surface_tolerance, "surface_tolerance");
  non_negative(contact_match_tolerance, "contact_match_tolerance");
  non_negative(continuity_tolerance, "continuity_tolerance");
  non_negative(endpoint_tolerance, "endpoint_tolerance");
  if (!std::isfinite(collision_margin)) {
    throw InputError(fmt::format("{}.collision_margin: expected a finite number", where));
  }
  positive(collision_min_step, "collision_min_step");
}

std::string PlanValidationFailure::Describe() const {
  std::string where;
  if (step < 0) {
    where = "plan";
  } else if (waypoint >= 0) {
    where = fmt::format("step {} waypoint {}", step, waypoint);
  } else if (segment >= 0) {
    where = fmt::format("step {} segment {} s={:.4g}", step, segment, s);
  } else {
    where = fmt::format("step {}", step);
  }
  std::string line = fmt::format("{}: {}: {}", where, check, message);
  if (occurrences > 1) line += fmt::format(" (and at {} more samples)", occurrences - 1);
  return line;
}

bool PlanValidationReport::Has(const std::string& check) const {
  return std::any_of(failures.begin(), failures.end(),
                     [&](const PlanValidationFailure& f) { return f.check == check; });
}

std::string PlanValidationReport::DescribeFailures() const {
  std::string text;
  for (const PlanValidationFailure& failure : failures) text += failure.Describe() + "\n";
  return text;
}

namespace {

using internal::ObjectGeometry;
using internal::PalmSignedDistance;
using internal::PointSegmentDistance;
using internal::SegmentSegmentDistance;
using internal::TraceClearance;

constexpr double kMm = 1000.0;

// ------------------------------------------------------------------ the validator

struct Segment {
  Eigen::Vector3d a_L, b_L;
  bool empty = false;
};

// A failure recorded for Validator::Fail(), replayed later.
struct FailCall {
  int step;
  std::string check, subject, message;
  int waypoint, segment;
  double s, severity;
};

// The failures of one step's checks, in the order the serial check makes them.
struct StepParts {
  std::vector<FailCall> pre, fc, post, samples;
};

class Validator {
 public:
  Validator(const Problem& problem, const Plan& plan, const PlanValidationOptions& options)
      : problem_(problem),
        hand_(problem.hand),
        plan_(plan),
        options_(options),
        object_(problem.object),
        data_(problem.hand),
        scale_(WrenchScale::FromObject(problem.object)),
        hulls_(plan.steps.size()) {
    X_WBox_ = hand_.X_WH() * hand_.palm().X_HBox;
    half_ = 0.5 * hand_.palm().size;
    has_palm_ = half_.minCoeff() > 0.0;
    // The object-check segment of every capsule with the tip stretch excluded: a distal-link
    // capsule is cut so that its rounded end stops tip_length before the fingertip (measured
    // along the capsule axis from the tip's projection on it); the stretch beyond may touch
    // the object (FingerModel::tip_length).
    body_.resize(hand_.num_fingers());
    for (int f = 0; f < hand_.num_fingers(); ++f) {
      const FingerModel& finger = hand_.finger(f);
      for (const Capsule& c : finger.capsules) {
        Segment s{c.p_La, c.p_Lb, false};
        if (c.link == finger.num_links() - 1) {
          const Eigen::Vector3d ab = c.p_Lb - c.p_La;
          const double len = ab.norm();
          const Eigen::Vector3d u =
              len > 0.0 ? Eigen::Vector3d(ab / len) : Eigen::Vector3d::UnitZ();
          const double keep = (finger.p_LT - c.p_La).dot(u) - finger.tip_length - c.radius;
          if (keep < 0.0) {
            s.empty = true;
          } else if (keep < len) {
            s.b_L = c.p_La + u * keep;
          }
        }
        body_[f].push_back(s);
      }
    }
  }

  PlanValidationReport Run() {
    report_.steps = static_cast<int>(plan_.steps.size());
    if (plan_.steps.empty()) {
      Fail(-1, "structure", "", "the plan has no steps");
    }
    // The checks of each step, in the order of the serial check; their failures are
    // recorded per step and replayed in that order at the end, so that the report does not
    // depend on the number of threads.
    std::vector<StepParts> parts(plan_.steps.size());
    std::vector<char> checked(plan_.steps.size(), 0);  // passed CheckStructure
    // The grasp carried from step to step, starting with the problem's start grasp.
    std::vector<std::optional<SurfacePoint>> grasp(hand_.num_fingers());
    for (const Contact& c : problem_.start_grasp.contacts) grasp[c.finger] = c.point;
    for (int k = 0; k < report_.steps; ++k) {
      const PlanStep& step = plan_.steps[k];
      step_ = k;
      sink_ = &parts[k].pre;
      (step.type == PlanStep::Type::kTransfer ? report_.transfers : report_.regrasps) += 1;
      report_.waypoints += static_cast<int>(step.waypoints.size());
      if (!CheckStructure(step)) {
        // Carry what can be read of the grasp on, so the next steps are judged against it.
        if (static_cast<int>(step.contacts.size()) == hand_.num_fingers()) {
          grasp = step.contacts;
          if (step.type == PlanStep::Type::kRegrasp && step.finger >= 0 &&
              step.finger < hand_.num_fingers()) {
            grasp[step.finger] = step.to;
          }
        }
        continue;
      }
      checked[k] = 1;
      CheckGraspCarried(step, grasp);
      if (k > 0 && CheckStructure(plan_.steps[k - 1], /*report=*/false)) {
        CheckContinuity(plan_.steps[k - 1].waypoints.back(), step.waypoints.front());
      }
      CheckStep(step, &parts[k]);
      grasp = GraspAfter(step);
    }
    sink_ = nullptr;

    // Force closure: the regrasps' hulls first, then those of the transfers that no
    // neighbouring regrasp implies (CheckForceClosure), then the samples of every step.
    std::vector<int> regrasps, transfers, all;
    for (int k = 0; k < report_.steps; ++k) {
      if (!checked[k]) continue;
      all.push_back(k);
      (plan_.steps[k].type == PlanStep::Type::kRegrasp ? regrasps : transfers).push_back(k);
    }
    RunInParallel(regrasps, [this](Validator&, int k) { ComputeHull(k); });
    std::vector<int> own_hulls;
    for (int k : transfers) {
      if (ImpliedBy(k) < 0) own_hulls.push_back(k);
    }
    RunInParallel(own_hulls, [this](Validator&, int k) { ComputeHull(k); });
    for (int k : all) {
      step_ = k;
      sink_ = &parts[k].fc;
      CheckForceClosure(k);
    }
    sink_ = nullptr;
    std::atomic<bool> stopped{false};
    const std::thread::id caller = std::this_thread::get_id();
    RunInParallel(all, [&](Validator& worker, int k) {
      worker.step_ = k;
      worker.sink_ = &parts[k].samples;
      worker.CheckSamples(plan_.steps[k], std::this_thread::get_id() == caller, &stopped);
    });
    report_.interrupted = stopped.load();

    for (int k = 0; k < report_.steps; ++k) {
      for (const auto* calls : {&parts[k].pre, &parts[k].fc, &parts[k].post, &parts[k].samples}) {
        for (const FailCall& c : *calls) {
          Fail(c.step, c.check, c.subject, c.message, c.waypoint, c.segment, c.s, c.severity);
        }
      }
    }
    if (report_.interrupted) return std::move(report_);
    CheckEnds(grasp);
    report_.passed = report_.failures.empty();
    return std::move(report_);
  }

 private:
  // Records a failure unless the same (step, check, subject) failed already in this step;
  // then it counts, and keeps the worse of the two (larger `severity`: how far a limit,
  // contact or clearance is violated) as the reported one.
  // While sink_ is set, the failure is recorded there instead; Run() replays the records in
  // the serial check's order.
  void Fail(int step, const std::string& check, const std::string& subject,
            const std::string& message, int waypoint = -1, int segment = -1, double s = 0.0,
            double severity = 0.0) {
    if (sink_ != nullptr) {
      sink_->push_back({step, check, subject, message, waypoint, segment, s, severity});
      return;
    }
    const std::string key = fmt::format("{}|{}|{}", step, check, subject);
    const auto it = seen_.find(key);
    if (it != seen_.end()) {
      PlanValidationFailure& failure = report_.failures[it->second];
      const int occurrences = failure.occurrences + 1;
      if (severity > severity_[it->second]) {
        failure = {step, waypoint, segment, s, check, message, occurrences};
        severity_[it->second] = severity;
      }
      failure.occurrences = occurrences;
      return;
    }
    seen_.emplace(key, report_.failures.size());
    report_.failures.push_back({step, waypoint, segment, s, check, message, 1});
    severity_.push_back(severity);
  }
  const std::string& Name(int f) const { return hand_.finger(f).name; }

  bool CheckStructure(const PlanStep& step, bool report = true) {
    std::vector<std::string> problems;
    const int n = hand_.num_fingers();
    if (static_cast<int>(step.contacts.size()) != n) {
      problems.push_back(fmt::format("{} contact entries for {} fingers", step.contacts.size(), n));
    }
    for (std::size_t f = 0; f < step.contacts.size(); ++f) {
      if (step.contacts[f] && !step.contacts[f]->p_OS.allFinite()) {
        problems.push_back(fmt::format("contact {} is not finite", f));
      }
    }
    if (step.type == PlanStep::Type::kRegrasp &&
        !(step.from.p_OS.allFinite() && step.to.p_OS.allFinite())) {
      problems.push_back("the regrasp's `from` or `to` is not finite");
    }
    if (step.waypoints.size() < 2) {
      problems.push_back(fmt::format("{} waypoints (at least 2 needed)", step.waypoints.size()));
    }
    for (std::size_t i = 0; i < step.waypoints.size(); ++i) {
      const PlanWaypoint& w = step.waypoints[i];
      bool ok = static_cast<int>(w.q.size()) == n;
      for (int f = 0; ok && f < n; ++f)
        ok = w.q[f].size() == hand_.num_joints(f) && w.q[f].allFinite();
      ok = ok && w.X_WO.matrix().allFinite();
      if (!ok)
        problems.push_back(fmt::format("waypoint {}: joint vectors do not match the hand", i));
    }
    if (step.type == PlanStep::Type::kRegrasp) {
      if (step.finger < 0 || step.finger >= n) {
        problems.push_back(fmt::format("regrasp finger {} out of range", step.finger));
      } else if (static_cast<int>(step.contacts.size()) == n && step.contacts[step.finger]) {
        problems.push_back("the regrasping finger is listed as holding");
      }
    }
    if (report) {
      for (const std::string& p : problems) Fail(step_, "structure", p, p);
    }
    return problems.empty();
  }

  bool SameContact(const SurfacePoint& a, const SurfacePoint& b) const {
    return (a.p_OS - b.p_OS).norm() <= options_.contact_match_tolerance;
  }

  void CheckGraspCarried(const PlanStep& step,
                         const std::vector<std::optional<SurfacePoint>>& grasp) {
    const char* check = step_ == 0 ? "start" : "grasp";
    const std::string before = step_ == 0 ? "the problem's start grasp"
                                          : fmt::format("the grasp after step {}", step_ - 1);
    for (int f = 0; f < hand_.num_fingers(); ++f) {
      const bool moving = step.type == PlanStep::Type::kRegrasp && f == step.finger;
      if (moving) {
        if (!grasp[f]) {
          Fail(step_, check, Name(f),
               fmt::format("{} regrasps but does not hold a contact in {}", Name(f), before));
        } else if (!SameContact(*grasp[f], step.from)) {
          Fail(step_, check, Name(f),
               fmt::format("{} regrasps from a contact {:.3g} mm away from its contact in {}",
                           Name(f), (grasp[f]->p_OS - step.from.p_OS).norm() * kMm, before));
        }
        continue;
      }
      if (grasp[f].has_value() != step.contacts[f].has_value()) {
        Fail(step_, check, Name(f),
             fmt::format("{} {} in this step but {} in {}", Name(f),
                         step.contacts[f] ? "holds" : "is free", grasp[f] ? "holds" : "is free",
                         before));
      } else if (grasp[f] && !SameContact(*grasp[f], *step.contacts[f])) {
        Fail(step_, check, Name(f),
             fmt::format("{}'s contact is {:.3g} mm away from its contact in {}", Name(f),
                         (grasp[f]->p_OS - step.contacts[f]->p_OS).norm() * kMm, before));
      }
    }
  }

  void CheckContinuity(const PlanWaypoint& end, const PlanWaypoint& start) {
    const double dp = (end.X_WO.translation() - start.X_WO.translation()).norm();
    const double da = RotationAngle(end.X_WO.linear().transpose() * start.X_WO.linear());
    if (dp > options_.continuity_tolerance || da > options_.continuity_tolerance) {
      Fail(step_, "continuity", "pose",
           fmt::format("the object pose jumps by {:.3g} mm, {:.3g} deg from the end of step {}",
                       dp * kMm, da * 180.0 / std::numbers::pi, step_ - 1),
           0);
    }
    for (int f = 0; f < hand_.num_fingers(); ++f) {
      const double dq = (end.q[f] - start.q[f]).cwiseAbs().maxCoeff();
      if (dq > options_.continuity_tolerance) {
        Fail(step_, "continuity", Name(f),
             fmt::format("{}'s joints jump by {:.3g} rad from the end of step {}", Name(f), dq,
                         step_ - 1),
             0);
      }
    }
  }

  void CheckEnds(const std::vector<std::optional<SurfacePoint>>& grasp) {
    if (plan_.steps.empty()) return;
    auto pose_check = [&](const Eigen::Isometry3d& X_plan, const Eigen::Isometry3d& X_problem,
                          int step, int waypoint, const char* check, const char* what) {
      const double dp = (X_plan.translation() - X_problem.translation()).norm();
      const double da = RotationAngle(X_plan.linear().transpose() * X_problem.linear());
      if (dp > options_.endpoint_tolerance || da > options_.endpoint_tolerance) {
        Fail(step, check, "pose",
             fmt::format("the object pose is {:.3g} mm, {:.3g} deg from the problem's {} pose",
                         dp * kMm, da * 180.0 / std::numbers::pi, what),
             waypoint);
      }
    };
    const PlanStep& first = plan_.steps.front();
    if (!first.waypoints.empty()) {
      pose_check(first.waypoints.front().X_WO, problem_.X_WO_start, 0, 0, "start", "start");
    }
    const int last = static_cast<int>(plan_.steps.size()) - 1;
    const PlanStep& final_step = plan_.steps.back();
    const GoalRegion& region = problem_.goal_region;
    if (!final_step.waypoints.empty() && region.exact()) {
      pose_check(final_step.waypoints.back().X_WO, problem_.X_WO_goal, last,
                 static_cast<int>(final_step.waypoints.size()) - 1, "goal", "goal");
    } else if (!final_step.waypoints.empty()) {
      // Any pose of the region: the position within its tolerance, the orientation within
      // its tolerance once a turn about the free axis is taken out.
      const Eigen::Isometry3d& X = final_step.waypoints.back().X_WO;
      const double dp = (X.translation() - problem_.X_WO_goal.translation()).norm();
      const double da = GoalOrientationError(region, problem_.X_WO_goal.linear(), X.linear());
      if (dp > region.position_tolerance + options_.endpoint_tolerance ||
          da > region.orientation_tolerance + options_.endpoint_tolerance) {
        Fail(last, "goal", "pose",
             fmt::format("the object pose is {:.3g} mm, {:.3g} deg from the problem's goal pose, "
                         "outside its region ({:.3g} mm, {:.3g} deg{})",
                         dp * kMm, da * 180.0 / std::numbers::pi,
                         region.position_tolerance * kMm,
                         region.orientation_tolerance * 180.0 / std::numbers::pi,
                         region.has_free_axis() ? ", free axis" : ""),
             static_cast<int>(final_step.waypoints.size()) - 1);
      }
    }
    // Without a goal grasp any final grasp is a goal (it holds the object: every step's
    // grasp is checked for force closure).
    if (static_cast<int>(grasp.size()) != hand_.num_fingers() ||
        problem_.goal_grasp.contacts.empty()) {
      return;
    }
    for (int f = 0; f < hand_.num_fingers(); ++f) {
      const Contact* goal = problem_.goal_grasp.Find(f);
      if ((goal != nullptr) != grasp[f].has_value()) {
        Fail(last, "goal", Name(f),
             fmt::format("{} {} at the end but {} in the problem's goal grasp", Name(f),
                         grasp[f] ? "holds" : "is free", goal ? "holds" : "is free"));
      } else if (goal && !SameContact(goal->point, *grasp[f])) {
        Fail(last, "goal", Name(f),
             fmt::format("{} ends {:.3g} mm away from its goal contact", Name(f),
                         (goal->point.p_OS - grasp[f]->p_OS).norm() * kMm));
      }
    }
  }

  // eps_L1 of a step's holding contacts by qhull (it depends only on the contacts, which do
  // not change within a step).
  struct HullVerdict {
    bool computed = false;
    bool spanning = false;  // qhull succeeded: the wrenches span the wrench space
    double eps_l1 = 0.0;
  };
  // Computes hulls_[k] (each k from one thread at a time; hulls_ is sized beforehand).
  void ComputeHull(int k) {
    HullVerdict& verdict = hulls_[k];
    verdict.computed = true;
    std::vector<PointContact> points;
    for (const std::optional<SurfacePoint>& contact : plan_.steps[k].contacts) {
      if (!contact) continue;
      // The normal is the model's (the face closest to the point), not the plan's.
      const ClosestPoint closest = problem_.object.FindClosestPoint(contact->p_OS);
      points.push_back({contact->p_OS, -closest.point.n_O});
    }
    if (points.empty()) return;
    const WrenchMatrix W = GraspWrenchMatrix(points, options_.contact, scale_, "plan contacts");
    const HullSummary hull = dexplan::ComputeHull(W, /*compute_volume=*/false);
    verdict.spanning = hull.status == SolverStatus::kSuccess;
    verdict.eps_l1 = verdict.spanning ? hull.min_facet_distance : 0.0;
  }

  // Whether step j's holding contacts are some of step k's: the same fingers hold the same
  // points (bit for bit, so the same normals), and k may have more.
  bool HoldsSubsetOf(int j, int k) const {
    const auto& sub = plan_.steps[j].contacts;
    const auto& super = plan_.steps[k].contacts;
    if (sub.size() != super.size()) return false;
    bool any = false;
    for (std::size_t f = 0; f < sub.size(); ++f) {
      if (!sub[f]) continue;
      if (!super[f] || sub[f]->p_OS != super[f]->p_OS) return false;
      any = true;
    }
    return any;
  }

  // The regrasp before or after transfer k (in that order) that implies its force closure,
  // or -1. A transfer's grasp holds every contact of the regrasp next to it and one more, so
  // its wrench hull contains that regrasp's: conv(W_S) within conv(W_C) for S within C, and
  // the largest ball about the origin inside the smaller hull lies inside the larger, so
  // eps_L1(C) >= eps_L1(S). When that regrasp's grasp passes, the transfer's passes too,
  // and its eps_L1 cannot lower the plan's smallest (min_eps_l1 takes the regrasp's): its
  // hull, the larger of the two (n contacts against n - 1), is not computed. Needs the
  // regrasps' hulls.
  int ImpliedBy(int k) const {
    for (int j : {k - 1, k + 1}) {
      if (j < 0 || j >= static_cast<int>(plan_.steps.size())) continue;
      const PlanStep& other = plan_.steps[j];
      if (other.type != PlanStep::Type::kRegrasp || !hulls_[j].computed ||
          !HoldsSubsetOf(j, k)) {
        continue;
      }
      if (hulls_[j].spanning && hulls_[j].eps_l1 > options_.min_eps_l1) return j;
    }
    return -1;
  }

  // Force closure of step k's holding contacts (eps_L1 > min_eps_l1), from its hull or the
  // neighbouring regrasp's (ImpliedBy).
  void CheckForceClosure(int k) {
    const PlanStep& step = plan_.steps[k];
    std::string names;
    for (int f = 0; f < hand_.num_fingers(); ++f) {
      if (step.contacts[f]) names += (names.empty() ? "" : ", ") + Name(f);
    }
    if (names.empty()) {
      Fail(step_, "force_closure", "", "no finger holds the object");
      return;
    }
    if (!hulls_[k].computed) {
      ++report_.fc_implied;  // a transfer ImpliedBy() a regrasp
      return;
    }
    ++report_.fc_tests;
    const HullVerdict& hull = hulls_[k];
    report_.min_eps_l1 = std::min(report_.min_eps_l1, hull.eps_l1);
    if (!hull.spanning) {
      Fail(step_, "force_closure", "",
           fmt::format("the holding contacts ({}) are not force closure: their wrenches do not "
                       "span the wrench space (qhull failed)",
                       names));
    } else if (!(hull.eps_l1 > options_.min_eps_l1)) {
      Fail(step_, "force_closure", "",
           fmt::format("the holding contacts ({}) are not force closure: eps_L1 = {:.3g} <= {:.3g}",
                       names, hull.eps_l1, options_.min_eps_l1));
    }
  }

  // Runs job(worker, k) for every k of `items`, on options_.threads threads (the caller's
  // among them), each with a worker Validator of its own for its geometry state; the
  // workers' counters are added to this report. Which thread runs which item does not
  // change any result.
  template <typename Job>
  void RunInParallel(const std::vector<int>& items, const Job& job) {
    if (items.empty()) return;
    const int threads = std::min<int>(options_.threads, static_cast<int>(items.size()));
    std::atomic<std::size_t> next{0};
    std::vector<std::unique_ptr<Validator>> workers(threads);
    std::vector<std::exception_ptr> errors(threads);
    auto work = [&](int t) {
      try {
        workers[t] = std::make_unique<Validator>(problem_, plan_, options_);
        for (std::size_t i = next++; i < items.size(); i = next++) job(*workers[t], items[i]);
      } catch (...) {
        errors[t] = std::current_exception();
        next = items.size();
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (std::thread& thread : pool) thread.join();
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    for (const std::unique_ptr<Validator>& w : workers) {
      report_.samples += w->report_.samples;
      report_.collision_tests += w->report_.collision_tests;
      report_.contact_checks += w->report_.contact_checks;
    }
  }

  void CheckSurface(const SurfacePoint& point, const std::string& what) {
    const double d = problem_.object.FindClosestPoint(point.p_OS).distance;
    if (d > options_.surface_tolerance) {
      Fail(step_, "surface", what,
           fmt::format("{} is {:.3g} mm off the object surface", what, d * kMm));
    }
  }

  // The checks of a step but its force closure and its samples: the surface checks into
  // parts->pre, those of a regrasp's motion into parts->post.
  void CheckStep(const PlanStep& step, StepParts* parts) {
    const bool regrasp = step.type == PlanStep::Type::kRegrasp;
    sink_ = &parts->pre;
    for (int f = 0; f < hand_.num_fingers(); ++f) {
      if (step.contacts[f]) CheckSurface(*step.contacts[f], fmt::format("{}'s contact", Name(f)));
    }
    if (regrasp) {
      CheckSurface(step.from, "the regrasp's `from` contact");
      CheckSurface(step.to, "the regrasp's `to` contact");
    }
    sink_ = &parts->post;
    const PlanWaypoint& w0 = step.waypoints.front();
    const int n = static_cast<int>(step.waypoints.size());
    if (regrasp) {
      // Only `finger` moves: the object pose and the other joints are those of waypoint 0.
      for (int i = 1; i < n; ++i) {
        const PlanWaypoint& w = step.waypoints[i];
        const double dp = (w.X_WO.translation() - w0.X_WO.translation()).norm();
        const double da = RotationAngle(w.X_WO.linear().transpose() * w0.X_WO.linear());
        if (dp > options_.continuity_tolerance || da > options_.continuity_tolerance) {
          Fail(step_, "regrasp_motion", "pose",
               fmt::format("the object moves during the regrasp ({:.3g} mm, {:.3g} deg)", dp * kMm,
                           da * 180.0 / std::numbers::pi),
               i);
        }
        for (int f = 0; f < hand_.num_fingers(); ++f) {
          if (f == step.finger) continue;
          const double dq = (w.q[f] - w0.q[f]).cwiseAbs().maxCoeff();
          if (dq > options_.continuity_tolerance) {
            Fail(step_, "regrasp_motion", Name(f),
                 fmt::format("{} moves ({:.3g} rad) while {} regrasps", Name(f), dq,
                             Name(step.finger)),
                 i);
          }
        }
      }
      // Its tip starts at `from` and ends at `to`.
      const Eigen::Vector3d p_first = FingertipPosition(hand_, step.finger, w0.q[step.finger]);
      const Eigen::Vector3d p_last =
          FingertipPosition(hand_, step.finger, step.waypoints.back().q[step.finger]);
      const double d_from = TipGap(step.finger, p_first, w0.X_WO * step.from.p_OS);
      const double d_to = TipGap(step.finger, p_last, step.waypoints.back().X_WO * step.to.p_OS);
      if (d_from > options_.waypoint_contact_tolerance) {
        Fail(step_, "regrasp_ends", "from",
             fmt::format("{}'s fingertip starts {:.3g} mm from its `from` contact",
                         Name(step.finger), d_from * kMm),
             0);
      }
      if (d_to > options_.waypoint_contact_tolerance) {
        Fail(step_, "regrasp_ends", "to",
             fmt::format("{}'s fingertip ends {:.3g} mm from its `to` contact", Name(step.finger),
                         d_to * kMm),
             n - 1);
      }
    }
  }

  // The samples of step step_: every waypoint, and between waypoints at the resolution.
  // Polls options_.stop on the thread that called ValidatePlan() only (`poll`; a caller's
  // clock need not be thread-safe) and `stopped` everywhere.
  void CheckSamples(const PlanStep& step, bool poll, std::atomic<bool>* stopped) {
    const int n = static_cast<int>(step.waypoints.size());
    for (int i = 0; i + 1 < n; ++i) {
      const PlanWaypoint& a = step.waypoints[i];
      const PlanWaypoint& b = step.waypoints[i + 1];
      const double translation = (b.X_WO.translation() - a.X_WO.translation()).norm();
      const double rotation = RotationAngle(a.X_WO.linear().transpose() * b.X_WO.linear());
      double joints = 0.0;
      for (int f = 0; f < hand_.num_fingers(); ++f) {
        joints = std::max(joints, (b.q[f] - a.q[f]).cwiseAbs().maxCoeff());
      }
      const double pieces = std::max({1.0, std::ceil(translation / options_.translation_step),
                                      std::ceil(rotation / options_.rotation_step),
                                      std::ceil(joints / options_.joint_step)});
      const int m = static_cast<int>(std::min<double>(pieces, options_.max_samples_per_segment));
      for (int k = i == 0 ? 0 : 1; k <= m; ++k) {
        if (stopped->load(std::memory_order_relaxed)) return;
        if (poll && options_.stop && options_.stop()) {
          stopped->store(true);
          return;
        }
        const double s = static_cast<double>(k) / m;
        PlanWaypoint sample;
        sample.X_WO = InterpolatePose(a.X_WO, b.X_WO, s);
        sample.q.resize(hand_.num_fingers());
        for (int f = 0; f < hand_.num_fingers(); ++f) sample.q[f] = a.q[f] + (b.q[f] - a.q[f]) * s;
        // At a waypoint, the failure names the waypoint; between, the segment and s.
        int waypoint = -1, segment = i;
        if (k == 0) waypoint = i, segment = -1;
        if (k == m) waypoint = i + 1, segment = -1;
        CheckSample(step, sample, waypoint, segment, s);
      }
    }
  }

  void CheckSample(const PlanStep& step, const PlanWaypoint& w, int waypoint, int segment,
                   double s) {
    ++report_.samples;
    const bool regrasp = step.type == PlanStep::Type::kRegrasp;
    const int nf = hand_.num_fingers();
    object_.SetPose(w.X_WO);
    for (int f = 0; f < nf; ++f) UpdateFingerKinematics(hand_, f, w.q[f], &data_.fingers[f]);
    auto fail = [&](const char* check, const std::string& subject, const std::string& message,
                    double severity) {
      Fail(step_, check, subject, message, waypoint, segment, s, severity);
    };
    // Joint limits, of every joint of the chain (a coupled joint at the angle its coupling
    // gives it).
    for (int f = 0; f < nf; ++f) {
      const FingerModel& finger = hand_.finger(f);
      const FingerJointVector angles = finger.JointAngles(w.q[f]);
      for (int j = 0; j < finger.num_links(); ++j) {
        const JointModel& joint = finger.joints[j];
        const double q = angles[j];
        if (q < joint.lower - options_.limit_tolerance ||
            q > joint.upper + options_.limit_tolerance) {
          fail("joint_limits", fmt::format("{} {}", Name(f), j),
               fmt::format("{} joint {} ({}) is at {:.4f} rad, outside [{:.4f}, {:.4f}]", Name(f),
                           j, joint.name, q, joint.lower, joint.upper),
               std::max(joint.lower - q, q - joint.upper));
        }
      }
    }
    // Holding fingertips on their contacts.
    const bool at_waypoint = waypoint >= 0;
    const double tolerance =
        at_waypoint ? options_.waypoint_contact_tolerance : options_.interpolated_contact_tolerance;
    for (int f = 0; f < nf; ++f) {
      if (!step.contacts[f]) continue;
      ++report_.contact_checks;
      const double d = TipGap(f, data_.fingers[f].p_WT, w.X_WO * step.contacts[f]->p_OS);
      if (d > tolerance) {
        fail("contact", Name(f),
             fmt::format("{}'s fingertip is {:.3g} mm off its contact (tolerance {:.3g} mm)",
                         Name(f), d * kMm, tolerance * kMm),
             d);
      }
      // A round tip on its contact touches the object there and nowhere deeper: its centre
      // is no nearer the surface than its radius (so the contact is the closest point).
      if (hand_.finger(f).tip_radius > 0.0) CheckTipOutside(f, tolerance, fail);
    }
    // The regrasping fingertip never inside the object (the tip sphere, for a round tip).
    // The same allowance as for the holding fingertips: interpolated joints drift.
    if (regrasp) CheckTipOutside(step.finger, tolerance, fail);
    CheckCollisions(step, fail);
  }

  // How far the fingertip of finger f at tip point p_WT is from touching the surface at p_W:
  // for a sharp tip |p_WT - p_W|, for a round tip of radius r the gap between the sphere and
  // the point, | |p_WT - p_W| - r |.
  double TipGap(int f, const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_W) const {
    return std::abs((p_WT - p_W).norm() - hand_.finger(f).tip_radius);
  }

  // Fails if finger f's fingertip (its tip point, or the tip sphere) reaches more than
  // `tolerance` into the object.
  template <typename FailFn>
  void CheckTipOutside(int f, double tolerance, const FailFn& fail) {
    const double r = hand_.finger(f).tip_radius;
    const double d = object_.SignedDistance(data_.fingers[f].p_WT) - r;
    if (d < -tolerance) {
      fail("penetration", Name(f),
           r > 0.0 ? fmt::format("{}'s fingertip sphere reaches {:.3g} mm into the object",
                                 Name(f), -d * kMm)
                   : fmt::format("{}'s fingertip is {:.3g} mm inside the object", Name(f),
                                 -d * kMm),
           -d);
    }
  }

  template <typename FailFn>
  void CheckCollisions(const PlanStep& step, const FailFn& fail) {
    const int nf = hand_.num_fingers();
    const double margin = options_.collision_margin;
    auto link = [&](int f, int c) {
      const Capsule& capsule = hand_.finger(f).capsules[c];
      return capsule.is_tip ? fmt::format("{} tip", Name(f))
                            : fmt::format("{} link {}", Name(f), capsule.link);
    };
    for (int f = 0; f < nf; ++f) {
      const FingerModel& finger = hand_.finger(f);
      const FingerData& data = data_.fingers[f];
      // Tip stretch excluded against the object for holding fingers and the regrasping one.
      const bool exclude_tip = step.contacts[f].has_value() ||
                               (step.type == PlanStep::Type::kRegrasp && f == step.finger);
      for (int c = 0; c < static_cast<int>(finger.capsules.size()); ++c) {
        const Capsule& capsule = finger.capsules[c];
        const Eigen::Isometry3d& X_WL = data.X_WL[capsule.link];
        const Eigen::Vector3d a = X_WL * capsule.p_La, b = X_WL * capsule.p_Lb;
        // Against the object.
        const Segment& body = body_[f][c];
        if (!(exclude_tip && body.empty)) {
          const Eigen::Vector3d oa = X_WL * body.a_L;
          const Eigen::Vector3d ob = exclude_tip ? X_WL * body.b_L : b;
          const double reach = PointSegmentDistance(object_.p_WC(), oa, ob);
          if (reach - object_.bounding_radius() - capsule.radius < margin) {
            ++report_.collision_tests;
            const double clearance =
                TraceClearance(oa, ob, capsule.radius, margin, options_.collision_min_step,
                               [&](const Eigen::Vector3d& p) { return object_.SignedDistance(p); });
            if (clearance < margin) {
              fail("collision", link(f, c) + " / object",
                   fmt::format("{} / object (clearance {:.3g} mm)", link(f, c), clearance * kMm),
                   -clearance);
            }
          }
        }
        // Against the palm (links of joint 0 are mounted on it).
        if (has_palm_ && capsule.link > 0) {
          ++report_.collision_tests;
          const Eigen::Isometry3d X_BoxW = X_WBox_.inverse();
          const double clearance = TraceClearance(
              a, b, capsule.radius, margin, options_.collision_min_step,
              [&](const Eigen::Vector3d& p) { return PalmSignedDistance(X_BoxW, half_, p); });
          if (clearance < margin) {
            fail("collision", link(f, c) + " / palm",
                 fmt::format("{} / palm (clearance {:.3g} mm)", link(f, c), clearance * kMm),
                 -clearance);
          }
        }
        // Against the links of the other fingers.
        for (int g = f + 1; g < nf; ++g) {
          const FingerModel& other = hand_.finger(g);
          for (int e = 0; e < static_cast<int>(other.capsules.size()); ++e) {
            const Capsule& oc = other.capsules[e];
            const Eigen::Isometry3d& X_WM = data_.fingers[g].X_WL[oc.link];
            ++report_.collision_tests;
            const double clearance = SegmentSegmentDistance(a, b, X_WM * oc.p_La, X_WM * oc.p_Lb) -
                                     capsule.radius - oc.radius;
            if (clearance < margin) {
              fail("collision", link(f, c) + " / " + link(g, e),
                   fmt::format("{} / {} (clearance {:.3g} mm)", link(f, c), link(g, e),
                               clearance * kMm),
                   -clearance);
            }
          }
        }
      }
    }
    // The object against the palm: its vertices inside the box, or the box corners inside it.
    if (has_palm_) {
      const Eigen::Isometry3d X_BoxW = X_WBox_.inverse();
      const double centre = PalmSignedDistance(X_BoxW, half_, object_.p_WC());
      if (centre - object_.bounding_radius() < margin) {
        ++report_.collision_tests;
        double clearance = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d& v : problem_.object.mesh().vertices) {
          clearance = std::min(clearance, PalmSignedDistance(X_BoxW, half_, object_.X_WO() * v));
        }
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1,
                                     (corner & 4) ? 1 : -1);
          clearance =
              std::min(clearance, object_.SignedDistance(X_WBox_ * sign.cwiseProduct(half_)));
        }
        if (clearance < margin) {
          fail("collision", "object / palm",
               fmt::format("object / palm (clearance {:.3g} mm)", clearance * kMm), -clearance);
        }
      }
    }
  }

  const Problem& problem_;
  const HandModel& hand_;
  const Plan& plan_;
  PlanValidationOptions options_;
  ObjectGeometry object_;
  HandData data_;
  WrenchScale scale_;
  Eigen::Isometry3d X_WBox_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_ = Eigen::Vector3d::Zero();
  bool has_palm_ = false;
  std::vector<std::vector<Segment>> body_;
  PlanValidationReport report_;
  std::map<std::string, std::size_t> seen_;
  std::vector<HullVerdict> hulls_;  // by step index
  std::vector<FailCall>* sink_ = nullptr;
  std::vector<double> severity_;
  int step_ = -1;
};

}  // namespace

PlanValidationReport ValidatePlan(const Problem& problem, const Plan& plan,
                                  const PlanValidationOptions& options) {
  options.Validate("validation");
  Validator validator(problem, plan, options);
  return validator.Run();
}

}  // namespace dexplan
