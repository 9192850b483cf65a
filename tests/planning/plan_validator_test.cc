// SPDX-License-Identifier: BSD-3-Clause
#include "planning/plan_validator.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <cmath>
#include <memory>
#include <vector>
#include <optional>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/problem.h"
#include "core/random.h"
#include "grasp/quality.h"
#include "grasp/wrench.h"
#include "planning/collision.h"
#include "planning/local_paths.h"
#include "planning/plan.h"
#include "planning/planner.h"
#include "tests/planning/plan_test_utils.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;
using test::kDeg;

// A physical plan on the sphere problem made by the planner's local planners: a transfer,
// a regrasp of east (40 degrees around the ball, as in local_paths_test), and a transfer,
// with a problem whose goal is where the plan ends.
struct SpherePlan {
  Problem problem;
  Plan plan;
};

SpherePlan MakeSpherePlan(const std::string& problem_file) {
  SpherePlan out;
  out.problem = LoadProblem(problem_file);
  const Problem& problem = out.problem;
  ValidityChecker checker(problem.hand, problem.object);
  SurfacePathFactory paths(problem.object);
  LocalPlanner planner(&checker, &paths);
  ManipulationConfiguration start =
      MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
  DEXPLAN_DEMAND(checker.Check(&start).valid());

  // 1. Transfer: up 3 mm and 3 degrees about y.
  Eigen::Isometry3d X_1 = start.X_WO;
  X_1.translation() += Eigen::Vector3d(0.001, 0.0, 0.003);
  X_1.linear() = Eigen::AngleAxisd(3 * kDeg, Eigen::Vector3d::UnitY()) * X_1.linear();
  const LocalPathResult t1 = planner.CheckTransfer(start, X_1);
  DEXPLAN_DEMAND(t1.valid);
  const PlanStep step1 = test::TransferStep(t1.configurations);

  // 2. Regrasp east.
  const ManipulationConfiguration& before = t1.configurations.back();
  const int east = problem.hand.FindFinger("east");
  const std::optional<SurfacePoint> target = problem.object.RadialRayCast(
      Eigen::Vector3d(0.9397 * std::cos(40 * kDeg), 0.9397 * std::sin(40 * kDeg), -0.342));
  DEXPLAN_DEMAND(target.has_value());
  const RegraspResult r = planner.PlanRegrasp(before, east, *target, 11);
  DEXPLAN_DEMAND(r.valid);
  const PlanStep step2 = test::RegraspStep(before, east, *target, r.joint_path);

  // 3. Transfer: down 2 mm, -4 degrees about x.
  ManipulationConfiguration after = r.end;
  after.q[east] = r.joint_path.back();
  Eigen::Isometry3d X_3 = after.X_WO;
  X_3.translation() += Eigen::Vector3d(0.0, 0.001, -0.002);
  X_3.linear() = Eigen::AngleAxisd(-4 * kDeg, Eigen::Vector3d::UnitX()) * X_3.linear();
  const LocalPathResult t3 = planner.CheckTransfer(after, X_3);
  DEXPLAN_DEMAND(t3.valid);
  PlanStep step3 = test::TransferStep(t3.configurations);
  // CheckTransfer re-solves the IK of its first configuration: start exactly where the
  // regrasp ended.
  step3.waypoints.front() = step2.waypoints.back();

  out.plan.problem = problem.name;
  out.plan.planner = "test";
  out.plan.steps = {step1, step2, step3};
  out.plan.stats.regrasps = 1;
  // The problem ends where the plan ends.
  out.problem.X_WO_goal = step3.waypoints.back().X_WO;
  out.problem.goal_grasp.contacts.clear();
  for (int f = 0; f < problem.hand.num_fingers(); ++f) {
    out.problem.goal_grasp.contacts.push_back({f, *step3.contacts[f], 0.0});
  }
  return out;
}

class PlanValidatorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sphere_ = std::make_unique<SpherePlan>(
        MakeSpherePlan(test::SeedProblemFile("sphere_reorientation")));
  }
  static void TearDownTestSuite() { sphere_.reset(); }

  const Problem& problem() const { return sphere_->problem; }
  const Plan& plan() const { return sphere_->plan; }
  int Finger(const char* name) const { return problem().hand.FindFinger(name); }

  // The failures with this check name.
  static std::vector<PlanValidationFailure> Failures(const PlanValidationReport& report,
                                                     const std::string& check) {
    std::vector<PlanValidationFailure> found;
    for (const PlanValidationFailure& f : report.failures) {
      if (f.check == check) found.push_back(f);
    }
    return found;
  }

  static std::unique_ptr<SpherePlan> sphere_;
};

std::unique_ptr<SpherePlan> PlanValidatorTest::sphere_;

TEST_F(PlanValidatorTest, PlanFromTheLocalPlannersPasses) {
  const Plan p = plan();
  ASSERT_EQ(p.steps.size(), 3u);
  const PlanValidationReport report = ValidatePlan(problem(), p);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
  EXPECT_TRUE(report.failures.empty());
  EXPECT_EQ(report.steps, 3);
  EXPECT_EQ(report.transfers, 2);
  EXPECT_EQ(report.regrasps, 1);
  int waypoints = 0;
  for (const PlanStep& step : p.steps) waypoints += static_cast<int>(step.waypoints.size());
  EXPECT_EQ(report.waypoints, waypoints);
  // Denser than the planner: its 2 mm / 2 deg steps are cut into 0.5 mm / 0.5 deg ones.
  EXPECT_GE(report.samples, 3 * (waypoints - 3));
  // One hull per step at most (the contacts are fixed within a step), and none for the two
  // transfers: each holds the regrasp's three contacts and one more.
  EXPECT_EQ(report.fc_tests, 1);
  EXPECT_EQ(report.fc_implied, 2);
  EXPECT_GT(report.collision_tests, report.samples);
  EXPECT_GT(report.contact_checks, 0);

  // The same after a JSON round trip.
  const Plan back = PlanFromJson(PlanToJson(p, problem().hand), problem().hand, "plan.json");
  EXPECT_TRUE(ValidatePlan(problem(), back).passed);
}

// The stop predicate is polled before every sample: one that fires ends the check there,
// interrupted and not passed; one that never fires changes nothing.
TEST_F(PlanValidatorTest, StopPredicateInterruptsTheCheck) {
  const Plan p = plan();
  const PlanValidationReport full = ValidatePlan(problem(), p);
  PlanValidationOptions never;
  std::int64_t polls = 0;
  never.stop = [&polls] {
    ++polls;
    return false;
  };
  const PlanValidationReport unstopped = ValidatePlan(problem(), p, never);
  EXPECT_TRUE(unstopped.passed);
  EXPECT_FALSE(unstopped.interrupted);
  EXPECT_EQ(polls, full.samples);
  EXPECT_EQ(unstopped.samples, full.samples);
  EXPECT_EQ(unstopped.collision_tests, full.collision_tests);

  PlanValidationOptions early;
  std::int64_t early_polls = 0;
  early.stop = [&early_polls] { return ++early_polls > 10; };
  const PlanValidationReport cut = ValidatePlan(problem(), p, early);
  EXPECT_TRUE(cut.interrupted);
  EXPECT_FALSE(cut.passed);
  EXPECT_TRUE(cut.failures.empty());
  EXPECT_EQ(cut.samples, 10);
}

// The threaded check (PlanValidationOptions::threads); scripts/tsan.sh runs these.
class ThreadedValidationTest : public PlanValidatorTest {
 protected:
  static PlanValidationReport Validate(const Problem& problem, const Plan& plan, int threads) {
    PlanValidationOptions options;
    options.threads = threads;
    return ValidatePlan(problem, plan, options);
  }
  static void ExpectSameReport(const PlanValidationReport& a, const PlanValidationReport& b) {
    EXPECT_EQ(a.passed, b.passed);
    EXPECT_EQ(a.interrupted, b.interrupted);
    EXPECT_EQ(a.DescribeFailures(), b.DescribeFailures());
    EXPECT_EQ(a.samples, b.samples);
    EXPECT_EQ(a.collision_tests, b.collision_tests);
    EXPECT_EQ(a.contact_checks, b.contact_checks);
    EXPECT_EQ(a.fc_tests, b.fc_tests);
    EXPECT_EQ(a.fc_implied, b.fc_implied);
    EXPECT_EQ(a.min_eps_l1, b.min_eps_l1);
  }
};

TEST_F(ThreadedValidationTest, TheReportDoesNotDependOnTheThreads) {
  // The planner's plan of the sphere (more steps than the fixture's), as it is and with
  // failures of several kinds in several steps.
  Problem sphere = LoadProblem(test::SeedProblemFile("sphere_reorientation"));
  const PlanResult result = MakePlanner("dmp", sphere, {}, 1)->Solve(Termination{});
  ASSERT_TRUE(result.plan.has_value()) << result.message;
  Plan broken = *result.plan;
  ASSERT_GE(broken.steps.size(), 6u);
  broken.steps[1].waypoints[1].q[0][1] = 3.0;                                // joint limits
  broken.steps[2].waypoints.back().X_WO.translation().x() += 0.002;          // contact
  broken.steps[4].contacts[1].reset();                                       // force closure
  broken.steps[5].waypoints.front().q[2][0] += 0.05;                         // continuity
  const PlanValidationReport serial = Validate(sphere, *result.plan, 1);
  EXPECT_TRUE(serial.passed) << serial.DescribeFailures();
  const PlanValidationReport broken_serial = Validate(sphere, broken, 1);
  EXPECT_FALSE(broken_serial.passed);
  for (const char* check : {"joint_limits", "contact", "force_closure", "continuity"}) {
    EXPECT_TRUE(broken_serial.Has(check)) << check;
  }
  for (int threads : {2, 3}) {
    SCOPED_TRACE(threads);
    ExpectSameReport(Validate(sphere, *result.plan, threads), serial);
    ExpectSameReport(Validate(sphere, broken, threads), broken_serial);
    ExpectSameReport(Validate(problem(), plan(), threads), Validate(problem(), plan(), 1));
  }
}

TEST_F(ThreadedValidationTest, StopIsPolledOnTheCallingThreadOnly) {
  Problem sphere = LoadProblem(test::SeedProblemFile("sphere_reorientation"));
  const PlanResult result = MakePlanner("dmp", sphere, {}, 1)->Solve(Termination{});
  ASSERT_TRUE(result.plan.has_value()) << result.message;
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> polls{0}, elsewhere{0};
  PlanValidationOptions options;
  options.threads = 2;
  options.stop = [&] {
    if (std::this_thread::get_id() != caller) ++elsewhere;
    return ++polls > 10;
  };
  const PlanValidationReport cut = ValidatePlan(sphere, *result.plan, options);
  EXPECT_TRUE(cut.interrupted);
  EXPECT_FALSE(cut.passed);
  EXPECT_EQ(elsewhere.load(), 0);
  EXPECT_EQ(polls.load(), 11);  // the first true ends it
  EXPECT_LT(cut.samples, Validate(sphere, *result.plan, 1).samples);
}

TEST_F(PlanValidatorTest, WaypointOffItsContactIsLocated) {
  Plan p = plan();
  const int north = Finger("north");
  p.steps[0].waypoints[1].q[north][1] += 0.03;
  const PlanValidationReport report = ValidatePlan(problem(), p);
  EXPECT_FALSE(report.passed);
  const auto failures = Failures(report, "contact");
  ASSERT_FALSE(failures.empty()) << report.DescribeFailures();
  EXPECT_EQ(failures[0].step, 0);
  // The first sample off the contact lies between waypoints 0 and 1 (the interpolation
  // drifts off); the waypoint itself is in the list too, or counted.
  EXPECT_THAT(failures[0].message, HasSubstr("north's fingertip is"));
  for (const PlanValidationFailure& f : report.failures) {
    EXPECT_EQ(f.step, 0) << f.Describe();
    EXPECT_TRUE(f.waypoint == 1 || f.segment == 0 || f.segment == 1) << f.Describe();
  }
}

TEST_F(PlanValidatorTest, JointOutsideItsLimitIsLocated) {
  Plan p = plan();
  const int east = Finger("east");
  PlanStep& regrasp = p.steps[1];
  const int mid = static_cast<int>(regrasp.waypoints.size()) / 2;
  regrasp.waypoints[mid].q[east][0] = problem().hand.finger(east).joints[0].upper + 0.01;
  const PlanValidationReport report = ValidatePlan(problem(), p);
  EXPECT_FALSE(report.passed);
  const auto failures = Failures(report, "joint_limits");
  ASSERT_EQ(failures.size(), 1u) << report.DescribeFailures();
  EXPECT_EQ(failures[0].step, 1);
  // The worst sample is reported (the waypoint; the interpolation leaves the limits just
  // before it and comes back just after); the others are counted.
  EXPECT_EQ(failures[0].waypoint, mid);
  EXPECT_GT(failures[0].occurrences, 1);
  EXPECT_THAT(failures[0].message, HasSubstr("east joint 0 (abduction)"));
  EXPECT_THAT(failures[0].Describe(), HasSubstr("step 1 waypoint " + std::to_string(mid) +
                                                ": joint_limits: east joint 0 (abduction) is at"));
}

TEST_F(PlanValidatorTest, FingerDrivenIntoTheObjectIsCaught) {
  Plan p = plan();
  const int east = Finger("east");
  PlanStep& regrasp = p.steps[1];
  // Near the end of the regrasp the fingertip is close to its new contact: flex the
  // proximal joint further and the finger goes into the ball.
  const int k = static_cast<int>(regrasp.waypoints.size()) - 2;
  regrasp.waypoints[k].q[east][1] += 0.6;
  const PlanValidationReport report = ValidatePlan(problem(), p);
  EXPECT_FALSE(report.passed);
  const auto penetration = Failures(report, "penetration");
  ASSERT_FALSE(penetration.empty()) << report.DescribeFailures();
  EXPECT_EQ(penetration[0].step, 1);
  EXPECT_THAT(penetration[0].message, HasSubstr("inside the object"));
  bool link_in_object = false;
  for (const PlanValidationFailure& f : Failures(report, "collision")) {
    link_in_object = link_in_object || (f.step == 1 && f.message.find("east link") == 0 &&
                                        f.message.find("/ object") != std::string::npos);
  }
  EXPECT_TRUE(link_in_object) << report.DescribeFailures();
  EXPECT_FALSE(report.Has("force_closure"));
  EXPECT_FALSE(report.Has("continuity"));
}

TEST_F(PlanValidatorTest, FingerDrivenIntoThePalmIsCaught) {
  Plan p = plan();
  const int east = Finger("east");
  PlanStep& regrasp = p.steps[1];
  const int mid = static_cast<int>(regrasp.waypoints.size()) / 2;
  // Proximal flexed flat over the palm, distal curled down into it; within the limits.
  regrasp.waypoints[mid].q[east] = Eigen::Vector3d(0.0, 90 * kDeg, 135 * kDeg);
  const PlanValidationReport report = ValidatePlan(problem(), p);
  EXPECT_FALSE(report.passed);
  EXPECT_FALSE(report.Has("joint_limits"));
  bool palm = false;
  for (const PlanValidationFailure& f : Failures(report, "collision")) {
    if (f.message.find("east link 2 / palm") == 0 && f.step == 1 &&
        (f.waypoint == mid || f.segment == mid - 1 || f.segment == mid)) {
      palm = true;
    }
  }
  EXPECT_TRUE(palm) << report.DescribeFailures();
}

TEST_F(PlanValidatorTest, TwoFingersMovingInOneRegraspAreCaught) {
  Plan p = plan();
  const int south = Finger("south");
  p.steps[1].waypoints[2].q[south][2] += 0.01;
  const PlanValidationReport report = ValidatePlan(problem(), p);
  EXPECT_FALSE(report.passed);
  const auto failures = Failures(report, "regrasp_motion");
  ASSERT_EQ(failures.size(), 1u) << report.DescribeFailures();
  EXPECT_EQ(failures[0].step, 1);
  EXPECT_EQ(failures[0].waypoint, 2);
  EXPECT_THAT(failures[0].message, HasSubstr("south moves"));
  EXPECT_THAT(failures[0].message, HasSubstr("while east regrasps"));
}

TEST_F(PlanValidatorTest, RegraspEndsOffItsContactsAreCaught) {
  Plan p = plan();
  // The regrasp claims to land 5 degrees further round than it does.
  p.steps[1].to = *problem().object.RadialRayCast(
      Eigen::Vector3d(0.9397 * std::cos(45 * kDeg), 0.9397 * std::sin(45 * kDeg), -0.342));
  const PlanValidationReport report = ValidatePlan(problem(), p);
  const auto failures = Failures(report, "regrasp_ends");
  ASSERT_EQ(failures.size(), 1u) << report.DescribeFailures();
  EXPECT_EQ(failures[0].step, 1);
  EXPECT_EQ(failures[0].waypoint, static_cast<int>(p.steps[1].waypoints.size()) - 1);
  EXPECT_THAT(failures[0].message, HasSubstr("ends"));
  // And then step 2 holds east elsewhere than the regrasp put it.
  bool grasp = false;
  for (const PlanValidationFailure& f : Failures(report, "grasp")) grasp |= f.step == 2;
  EXPECT_TRUE(grasp) << report.DescribeFailures();
}

TEST_F(PlanValidatorTest, GapBetweenStepsIsCaught) {
  Plan p = plan();
  // Step 2 starts 1 mm away from where step 1 ended: all of it moved, so its own contacts
  // hold, but there is a jump.
  for (PlanWaypoint& w : p.steps[2].waypoints) w.X_WO.translation().z() += 0.001;
  Problem problem_moved = problem();
  problem_moved.X_WO_goal.translation().z() += 0.001;
  const PlanValidationReport report = ValidatePlan(problem_moved, p);
  const auto failures = Failures(report, "continuity");
  ASSERT_FALSE(failures.empty()) << report.DescribeFailures();
  EXPECT_EQ(failures[0].step, 2);
  EXPECT_EQ(failures[0].waypoint, 0);
  EXPECT_THAT(failures[0].message, HasSubstr("jumps by 1 mm"));
  EXPECT_FALSE(report.Has("goal"));
}

TEST_F(PlanValidatorTest, WrongStartOrGoalIsCaught) {
  Problem wrong = problem();
  wrong.X_WO_start.translation().x() += 0.002;
  wrong.X_WO_goal.linear() =
      Eigen::AngleAxisd(1 * kDeg, Eigen::Vector3d::UnitZ()) * wrong.X_WO_goal.linear();
  PlanValidationReport report = ValidatePlan(wrong, plan());
  ASSERT_EQ(Failures(report, "start").size(), 1u) << report.DescribeFailures();
  EXPECT_EQ(Failures(report, "start")[0].step, 0);
  EXPECT_THAT(Failures(report, "start")[0].message, HasSubstr("2 mm"));
  ASSERT_EQ(Failures(report, "goal").size(), 1u) << report.DescribeFailures();
  EXPECT_EQ(Failures(report, "goal")[0].step, 2);
  EXPECT_THAT(Failures(report, "goal")[0].message, HasSubstr("1 deg"));

  // A goal grasp with west elsewhere, and a start grasp with north free.
  wrong = problem();
  const int west = Finger("west"), north = Finger("north");
  wrong.goal_grasp.contacts[west].point =
      *problem().object.RadialRayCast(Eigen::Vector3d(-1, 0.1, 0));
  wrong.start_grasp.contacts.erase(wrong.start_grasp.contacts.begin() + north);
  report = ValidatePlan(wrong, plan());
  ASSERT_EQ(Failures(report, "goal").size(), 1u) << report.DescribeFailures();
  EXPECT_THAT(Failures(report, "goal")[0].message, HasSubstr("west ends"));
  ASSERT_EQ(Failures(report, "start").size(), 1u) << report.DescribeFailures();
  EXPECT_THAT(Failures(report, "start")[0].message,
              HasSubstr("north holds in this step but is free"));
}

TEST_F(PlanValidatorTest, GraspThatIsNotForceClosureIsCaught) {
  Plan p = plan();
  // During the regrasp, only west and south hold (north let go as well): two opposite
  // point contacts can't resist a torque about the line between them.
  const int north = Finger("north");
  p.steps[1].contacts[north].reset();
  const PlanValidationReport report = ValidatePlan(problem(), p);
  const auto failures = Failures(report, "force_closure");
  ASSERT_EQ(failures.size(), 1u) << report.DescribeFailures();
  EXPECT_EQ(failures[0].step, 1);
  EXPECT_THAT(failures[0].message,
              HasSubstr("the holding contacts (west, south) are not force closure"));
  // A regrasp that fails implies nothing: both transfers get hulls of their own.
  EXPECT_EQ(report.fc_tests, 3);
  EXPECT_EQ(report.fc_implied, 0);
}

// eps_L1 of each step's holding contacts, computed here as the validator defines it.
std::vector<double> StepEpsL1(const Problem& problem, const Plan& plan) {
  const PlanValidationOptions options;
  const WrenchScale scale = WrenchScale::FromObject(problem.object);
  std::vector<double> eps;
  for (const PlanStep& step : plan.steps) {
    std::vector<PointContact> points;
    for (const std::optional<SurfacePoint>& c : step.contacts) {
      if (!c) continue;
      points.push_back({c->p_OS, -problem.object.FindClosestPoint(c->p_OS).point.n_O});
    }
    const HullSummary hull =
        ComputeHull(GraspWrenchMatrix(points, options.contact, scale, "test"), false);
    eps.push_back(hull.status == SolverStatus::kSuccess ? hull.min_facet_distance : 0.0);
  }
  return eps;
}

TEST_F(PlanValidatorTest, ATransferNextToAPassingRegraspNeedsNoHullOfItsOwn) {
  // The claim behind it: a transfer holds the regrasp's contacts and one more, and its
  // eps_L1 is at least the regrasp's, so the plan's smallest eps_L1 is the regrasp's.
  const std::vector<double> eps = StepEpsL1(problem(), plan());
  ASSERT_EQ(eps.size(), 3u);
  EXPECT_GT(eps[1], 0.0);
  EXPECT_GE(eps[0], eps[1]);
  EXPECT_GE(eps[2], eps[1]);
  const PlanValidationReport report = ValidatePlan(problem(), plan());
  EXPECT_EQ(report.min_eps_l1, *std::min_element(eps.begin(), eps.end()));

  // A transfer whose contacts are not a superset of the regrasp's (west moved by 1 um) gets
  // a hull of its own; the one before it is still implied.
  Plan p = plan();
  const int west = Finger("west");
  p.steps[2].contacts[west]->p_OS += Eigen::Vector3d(1e-6, 0.0, 0.0);
  const PlanValidationReport moved = ValidatePlan(problem(), p);
  EXPECT_EQ(moved.fc_tests, 2);
  EXPECT_EQ(moved.fc_implied, 1);
}

TEST_F(PlanValidatorTest, EveryFailureIsReportedNotOnlyTheFirst) {
  Plan p = plan();
  p.steps[1].waypoints[2].q[Finger("south")][2] += 0.01;
  p.steps[2].waypoints.back().q[Finger("west")][0] = -1.0;  // below -30 deg
  const PlanValidationReport report = ValidatePlan(problem(), p);
  EXPECT_TRUE(report.Has("regrasp_motion"));
  EXPECT_TRUE(report.Has("joint_limits"));
  EXPECT_TRUE(report.Has("contact"));
  const std::string text = report.DescribeFailures();
  EXPECT_THAT(text, HasSubstr("step 1 waypoint 2: regrasp_motion: south moves"));
  EXPECT_THAT(text, HasSubstr(": joint_limits: west joint 0 (abduction)"));
  EXPECT_EQ(Failures(report, "joint_limits")[0].step, 2);
}

TEST_F(PlanValidatorTest, MalformedPlansAreReportedNotCrashed) {
  Plan p = plan();
  p.steps[0].waypoints[1].q.pop_back();
  p.steps[2].waypoints.resize(1);
  const PlanValidationReport report = ValidatePlan(problem(), p);
  const auto failures = Failures(report, "structure");
  ASSERT_EQ(failures.size(), 2u) << report.DescribeFailures();
  EXPECT_EQ(failures[0].step, 0);
  EXPECT_EQ(failures[1].step, 2);
  EXPECT_FALSE(ValidatePlan(problem(), Plan()).passed);
}

TEST_F(PlanValidatorTest, ClearanceIsMeasured) {
  // The seed hand's proximal capsules (radius 9 mm) start 15 mm above the palm, so they keep
  // exactly 6 mm from it; the distal links keep about 4 mm from the ball outside the tip
  // stretch (after the regrasp). A demanded clearance margin of 3 mm passes, one of 6.5 mm
  // fails on the palm with the smallest clearance measured.
  PlanValidationOptions options;
  options.collision_margin = 0.003;
  PlanValidationReport report = ValidatePlan(problem(), plan(), options);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
  options.collision_margin = 0.0065;
  report = ValidatePlan(problem(), plan(), options);
  EXPECT_FALSE(report.passed);
  EXPECT_THAT(report.DescribeFailures(),
              HasSubstr("step 0 waypoint 0: collision: east link 1 / palm (clearance 6 mm)"));
  for (const PlanValidationFailure& f : report.failures) {
    EXPECT_EQ(f.check, "collision") << f.Describe();
  }
}

// The validator's own geometry against the planner's FCL world, on random joint
// configurations near `q_start` (each joint within 0.4 rad of it), the object at its start
// pose: with free fingers (whole capsules checked) and with the fingers of `grasp` holding
// (tip stretch excluded against the object). Where FCL finds a clearance or penetration of more than
// 0.5 mm, the two must agree.
void ExpectCollisionVerdictsAgreeWithFcl(const Problem& problem,
                                         const std::vector<FingerJointVector>& q_start,
                                         const std::vector<std::optional<SurfacePoint>>& grasp) {
  const HandModel& hand = problem.hand;
  CollisionWorld world(hand, problem.object);
  world.SetObjectPose(problem.X_WO_start);
  HandData data(hand);
  for (const bool grasping : {false, true}) {
    SCOPED_TRACE(grasping ? "grasping" : "free");
    RandomGenerator rng(7);
    int agreed = 0, colliding = 0, compared = 0;
    for (int trial = 0; trial < 150; ++trial) {
      PlanWaypoint w{problem.X_WO_start, {}};
      for (int f = 0; f < hand.num_fingers(); ++f) {
        FingerJointVector q(hand.num_joints(f));
        for (int j = 0; j < q.size(); ++j) {
          const JointModel& joint = hand.finger(f).joints[j];
          q[j] = std::clamp(q_start[f][j] + rng.Uniform(-0.4, 0.4), joint.lower, joint.upper);
        }
        w.q.push_back(q);
        UpdateFingerKinematics(hand, f, q, &data.fingers[f]);
        world.SetFinger(f, data.fingers[f], grasping && grasp[f].has_value());
      }
      const DistanceReport distance = world.MinimumDistance();
      if (std::abs(distance.distance) < 5e-4) continue;
      ++compared;
      const bool fcl = world.CheckCollision().in_collision;
      PlanStep step;
      step.contacts = grasp;
      if (!grasping) step.contacts.assign(hand.num_fingers(), std::nullopt);
      step.waypoints = {w, w};
      Plan p;
      p.steps = {step};
      const bool ours = ValidatePlan(problem, p).Has("collision");
      agreed += fcl == ours ? 1 : 0;
      colliding += fcl ? 1 : 0;
    }
    EXPECT_GT(compared, 100);
    EXPECT_GT(colliding, 8);  // both verdicts occur
    EXPECT_LT(colliding, compared - 8);
    EXPECT_EQ(agreed, compared);
  }
}

TEST_F(PlanValidatorTest, CollisionVerdictsAgreeWithFcl) {
  ExpectCollisionVerdictsAgreeWithFcl(problem(), plan().steps[0].waypoints[0].q,
                                      plan().steps[0].contacts);
}

// A coarse torus (4 x 3 segments, tests/data/problems/torus_coarse.yaml) is not
// star-shaped, so the validator's inside test is the winding number. Outside points near its
// rim's vertices lie behind the plane of a face the closest-point query may pick, which made
// the validator report links tens of millimetres inside the object on this valid plan.
class CoarseTorusTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    problem_ = std::make_unique<Problem>(
        LoadProblem(DEXPLAN_SOURCE_DIR "/tests/data/problems/torus_coarse.yaml"));
    plan_ = std::make_unique<Plan>(
        LoadPlan(DEXPLAN_SOURCE_DIR "/tests/data/plans/torus_coarse_seed2.json", problem_->hand));
  }
  static void TearDownTestSuite() {
    plan_.reset();
    problem_.reset();
  }
  static std::unique_ptr<Problem> problem_;
  static std::unique_ptr<Plan> plan_;
};

std::unique_ptr<Problem> CoarseTorusTest::problem_;
std::unique_ptr<Plan> CoarseTorusTest::plan_;

TEST_F(CoarseTorusTest, ValidPlanPasses) {
  ASSERT_FALSE(problem_->object.is_star_shaped());
  const PlanValidationReport report = ValidatePlan(*problem_, *plan_);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
  EXPECT_GT(report.collision_tests, 100000);  // the plan was checked, not skipped
}

TEST_F(CoarseTorusTest, CollisionVerdictsAgreeWithFcl) {
  ExpectCollisionVerdictsAgreeWithFcl(*problem_, plan_->steps[0].waypoints[0].q,
                                      plan_->steps[0].contacts);
}

// The same plan with the round-tipped seed hand (8 mm fingertip spheres).
TEST(RoundTipPlanValidatorTest, PlanWithRoundTipsPassesAndWrongRadiiFail) {
  const SpherePlan round = MakeSpherePlan(
      DEXPLAN_SOURCE_DIR "/tests/data/problems/sphere_reorientation_round_tips.yaml");
  ASSERT_GT(round.problem.hand.finger(0).tip_radius, 0.0);
  const PlanValidationReport passed = ValidatePlan(round.problem, round.plan);
  EXPECT_TRUE(passed.passed) << passed.DescribeFailures();
  const auto checks = [](const PlanValidationReport& report) {
    std::set<std::string> names;
    for (const PlanValidationFailure& f : report.failures) names.insert(f.check);
    return names;
  };
  // Each tip 0.5 mm larger: every tip sphere reaches 0.5 mm into the ball at its contact.
  // Tip points and joints are unchanged, so this is only the radius the validator uses.
  const auto with_radius = [&](double radius) {
    Problem problem = round.problem;
    std::vector<FingerModel> fingers = problem.hand.fingers();
    for (FingerModel& finger : fingers) finger.tip_radius = radius;
    problem.hand = HandModel(problem.hand.name(), problem.hand.X_WH(), problem.hand.palm(),
                             fingers, "test");
    return problem;
  };
  const PlanValidationReport larger = ValidatePlan(with_radius(0.0085), round.plan);
  EXPECT_FALSE(larger.passed);
  EXPECT_TRUE(checks(larger).contains("contact"));
  EXPECT_TRUE(checks(larger).contains("penetration"));
  // Sharp tips at the spheres' centres: 8 mm off every contact.
  const PlanValidationReport sharp = ValidatePlan(with_radius(0.0), round.plan);
  EXPECT_FALSE(sharp.passed);
  EXPECT_TRUE(checks(sharp).contains("contact"));
  EXPECT_FALSE(checks(sharp).contains("penetration"));
}

TEST(PlanValidationOptionsTest, RejectsNonsense) {
  PlanValidationOptions options;
  EXPECT_NO_THROW(options.Validate());
  options.translation_step = 0.0;
  EXPECT_THROW(options.Validate(), InputError);
  options = {};
  options.max_samples_per_segment = 0;
  EXPECT_THROW(options.Validate(), InputError);
  options = {};
  options.waypoint_contact_tolerance = std::nan("");
  EXPECT_THROW(options.Validate(), InputError);
  for (int threads : {0, 65}) {
    options = {};
    options.threads = threads;
    EXPECT_THROW(options.Validate(), InputError);
  }
}

}  // namespace
}  // namespace dexplan
