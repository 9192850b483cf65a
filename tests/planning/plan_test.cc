// SPDX-License-Identifier: BSD-3-Clause
#include "planning/plan.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/problem.h"
#include "core/se3.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;

const HandModel& Hand() {
  static const HandModel hand = test::FourFingerHand();
  return hand;
}

SurfacePoint Point(double x, double y, double z, int face) {
  SurfacePoint p;
  p.p_OS = Eigen::Vector3d(x, y, z);
  p.n_O = p.p_OS.normalized();
  p.face = face;
  return p;
}

PlanWaypoint Waypoint(double t) {
  PlanWaypoint w;
  // Numbers with many significant digits, so that an inexact round trip would show.
  w.X_WO = MakePose(Eigen::Vector3d(0.1 * t, std::sqrt(2.0) * 1e-3 + t / 3.0, 0.085 + t / 7.0),
                    Eigen::Vector3d(0.3 * t, -0.7 / 3.0, std::acos(-1.0) * t));
  for (int f = 0; f < Hand().num_fingers(); ++f) {
    FingerJointVector q(Hand().num_joints(f));
    for (int j = 0; j < q.size(); ++j) q[j] = std::sin(1.0 + f + 0.37 * j + t) / 3.0;
    w.q.push_back(q);
  }
  return w;
}

// A synthetic plan: a transfer with all four fingers, then a regrasp of north. The numbers
// are not a physical plan (that is plan_validator_test's job), only awkward doubles.
Plan MakePlan() {
  Plan plan;
  plan.problem = "sphere_reorientation";
  plan.planner = "dmp";
  plan.seed = 18446744073709551557ull;  // the largest 64-bit prime: needs all 64 bits
  PlanStep transfer;
  transfer.type = PlanStep::Type::kTransfer;
  for (int f = 0; f < 4; ++f)
    transfer.contacts.push_back(Point(0.1 * f + 1.0 / 3, -0.2, 0.3, 7 * f));
  transfer.waypoints = {Waypoint(0.0), Waypoint(0.5), Waypoint(1.0)};
  PlanStep regrasp;
  regrasp.type = PlanStep::Type::kRegrasp;
  regrasp.contacts = transfer.contacts;
  regrasp.finger = 1;
  regrasp.from = *regrasp.contacts[1];
  regrasp.contacts[1].reset();
  regrasp.to = Point(-0.01, 0.02 / 3.0, 1e-17, 1279);
  regrasp.waypoints = {Waypoint(1.0), Waypoint(1.25)};
  plan.steps = {transfer, regrasp};
  plan.stats.time_total = 0.123456789012345678;
  plan.stats.time_graph = 1.0 / 3.0;
  plan.stats.time_search = 1e-300;
  plan.stats.time_decompose = 2.5e-5;
  plan.stats.time_minimise = 0.0;
  plan.stats.time_smooth = 7.0;
  plan.stats.nodes = 1234;
  plan.stats.edges = 5678;
  plan.stats.components = 3;
  plan.stats.counters.ik_solves = 9876543210;
  plan.stats.counters.fc_tests = 42;
  plan.stats.counters.collision_checks = 1;
  plan.stats.regrasps = 1;
  plan.stats.regrasps_before_minimisation = 4;
  plan.stats.samples = 321;
  plan.stats.path_length = 0.125;
  plan.stats.path_length_before_smoothing = 0.5;
  plan.stats.time_sampling = 0.25;
  plan.stats.rotation_travelled = 2.0 / 3.0;
  plan.stats.start_goal_angle = std::acos(-1.0);
  plan.stats.short_transfers = 7;
  plan.stats.regrasps_lower_bound = 3;
  plan.stats.min_eps_l1 = 1.0 / 3000.0;
  plan.stats.min_friction = 0.1 + 0.2;
  plan.stats.max_approach_angle = 1.0 / 7.0;
  // Three plans, each cheaper than the one before, the last returned after 4 rounds.
  plan.stats.cost_history = {{0.1 + 0.2, 5.0 / 3.0}, {0.7, 1.0 + 1e-13}, {2.0 / 3.0 + 1.0, 0.5}};
  plan.stats.first_cost = 5.0 / 3.0;
  plan.stats.first_cost_time = 0.1 + 0.2;
  plan.stats.final_cost = 0.5;
  plan.stats.final_cost_time = 2.0 / 3.0 + 1.0;
  plan.stats.optimise_rounds = 4;
  return plan;
}

void ExpectSamePoint(const SurfacePoint& a, const SurfacePoint& b) {
  EXPECT_EQ(a.p_OS, b.p_OS);
  EXPECT_EQ(a.n_O, b.n_O);
  EXPECT_EQ(a.face, b.face);
}

TEST(PlanTest, NamesAndRegraspCount) {
  EXPECT_EQ(ToString(PlanStep::Type::kTransfer), "transfer");
  EXPECT_EQ(ToString(PlanStep::Type::kRegrasp), "regrasp");
  const Plan plan = MakePlan();
  EXPECT_EQ(plan.num_regrasps(), 1);
  EXPECT_EQ(Plan().num_regrasps(), 0);
}

// The plan's shape, against a second computation of each quantity.
TEST(PlanTest, RotationShortTransfersAndRegraspLowerBound) {
  const Plan plan = MakePlan();
  // The transfer's rotation, summed over its waypoints with Eigen's angle-axis conversion.
  double expected = 0.0;
  const std::vector<PlanWaypoint>& w = plan.steps[0].waypoints;
  for (std::size_t k = 1; k < w.size(); ++k) {
    expected += Eigen::AngleAxisd(w[k - 1].X_WO.linear().transpose() * w[k].X_WO.linear()).angle();
  }
  EXPECT_GT(expected, 1.0);
  EXPECT_NEAR(ObjectRotationTravelled(plan.steps), expected, 1e-12);
  // A regrasp's waypoints never count (the object is still; these ones are not).
  EXPECT_EQ(ObjectRotationTravelled({plan.steps[1]}), 0.0);

  // Transfers under 1 mm and 1 degree, at every waypoint.
  PlanStep small = plan.steps[0];
  small.waypoints = {Waypoint(0.0), Waypoint(0.0), Waypoint(0.0)};
  small.waypoints[1].X_WO.translate(Eigen::Vector3d(0.0009, 0.0, 0.0));
  small.waypoints[2].X_WO.rotate(Eigen::AngleAxisd(0.017, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(CountShortTransfers({small, plan.steps[1], small}), 2);
  PlanStep moved = small;
  moved.waypoints[1].X_WO.translate(Eigen::Vector3d(0.0002, 0.0, 0.0));  // 1.1 mm away
  EXPECT_EQ(CountShortTransfers({moved}), 0);
  PlanStep turned = small;
  turned.waypoints[2].X_WO.rotate(Eigen::AngleAxisd(0.001, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(CountShortTransfers({turned}), 0);  // 1.03 degrees
  EXPECT_EQ(CountShortTransfers({plan.steps[0]}), 0);
  EXPECT_EQ(CountShortTransfers({turned}, 0.002, 0.02), 1);

  // Fingers grasping in both with other contacts; a free finger in either does not count.
  ManipulationConfiguration a = StartOf(plan.steps[0]);
  ManipulationConfiguration b = a;
  EXPECT_EQ(RegraspLowerBound(a, b), 0);
  b.contacts[1] = Point(0.0, 0.0, 0.03, 5);
  b.contacts[3] = Point(0.03, 0.0, 0.0, 6);
  EXPECT_EQ(RegraspLowerBound(a, b), 2);
  b.contacts[3].reset();
  EXPECT_EQ(RegraspLowerBound(a, b), 1);
}

TEST(PlanTest, JsonRoundTripIsBitExact) {
  const Plan plan = MakePlan();
  const std::string json = PlanToJson(plan, Hand());
  const Plan back = PlanFromJson(json, Hand(), "plan.json");
  EXPECT_EQ(back.problem, plan.problem);
  EXPECT_EQ(back.planner, plan.planner);
  EXPECT_EQ(back.seed, plan.seed);
  ASSERT_EQ(back.steps.size(), plan.steps.size());
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const PlanStep& a = plan.steps[k];
    const PlanStep& b = back.steps[k];
    EXPECT_EQ(a.type, b.type);
    EXPECT_EQ(a.finger, b.finger);
    ExpectSamePoint(a.from, b.from);
    ExpectSamePoint(a.to, b.to);
    ASSERT_EQ(a.contacts.size(), b.contacts.size());
    for (std::size_t f = 0; f < a.contacts.size(); ++f) {
      ASSERT_EQ(a.contacts[f].has_value(), b.contacts[f].has_value());
      if (a.contacts[f]) ExpectSamePoint(*a.contacts[f], *b.contacts[f]);
    }
    ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
    for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
      // Bit-exact: operator== on the matrices, no tolerance.
      EXPECT_EQ(a.waypoints[i].X_WO.matrix(), b.waypoints[i].X_WO.matrix());
      ASSERT_EQ(a.waypoints[i].q.size(), b.waypoints[i].q.size());
      for (std::size_t f = 0; f < a.waypoints[i].q.size(); ++f) {
        EXPECT_EQ(a.waypoints[i].q[f], b.waypoints[i].q[f]);
      }
    }
  }
  EXPECT_EQ(back.stats.time_total, plan.stats.time_total);
  EXPECT_EQ(back.stats.time_graph, plan.stats.time_graph);
  EXPECT_EQ(back.stats.time_search, plan.stats.time_search);
  EXPECT_EQ(back.stats.time_decompose, plan.stats.time_decompose);
  EXPECT_EQ(back.stats.time_smooth, plan.stats.time_smooth);
  EXPECT_EQ(back.stats.nodes, 1234);
  EXPECT_EQ(back.stats.edges, 5678);
  EXPECT_EQ(back.stats.components, 3);
  EXPECT_EQ(back.stats.counters.ik_solves, 9876543210);
  EXPECT_EQ(back.stats.counters.fc_tests, 42);
  EXPECT_EQ(back.stats.counters.collision_checks, 1);
  EXPECT_EQ(back.stats.regrasps, 1);
  EXPECT_EQ(back.stats.regrasps_before_minimisation, 4);
  EXPECT_EQ(back.stats.samples, 321);
  EXPECT_EQ(back.stats.path_length, 0.125);
  EXPECT_EQ(back.stats.path_length_before_smoothing, 0.5);
  EXPECT_EQ(back.stats.time_sampling, 0.25);
  EXPECT_EQ(back.stats.rotation_travelled, 2.0 / 3.0);
  EXPECT_EQ(back.stats.start_goal_angle, std::acos(-1.0));
  EXPECT_EQ(back.stats.short_transfers, 7);
  EXPECT_EQ(back.stats.regrasps_lower_bound, 3);
  EXPECT_EQ(back.stats.min_eps_l1, 1.0 / 3000.0);
  EXPECT_EQ(back.stats.min_friction, 0.1 + 0.2);
  EXPECT_EQ(back.stats.max_approach_angle, 1.0 / 7.0);
  EXPECT_EQ(back.stats.first_cost, 5.0 / 3.0);
  EXPECT_EQ(back.stats.first_cost_time, 0.1 + 0.2);
  EXPECT_EQ(back.stats.final_cost, 0.5);
  EXPECT_EQ(back.stats.final_cost_time, 2.0 / 3.0 + 1.0);
  EXPECT_EQ(back.stats.optimise_rounds, 4);
  ASSERT_EQ(back.stats.cost_history.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.stats.cost_history[i].time, plan.stats.cost_history[i].time);
    EXPECT_EQ(back.stats.cost_history[i].cost, plan.stats.cost_history[i].cost);
  }
  // And writing it again gives the same bytes.
  EXPECT_EQ(PlanToJson(back, Hand()), json);
}

TEST(PlanTest, OutputIsDeterministicAndNamesFingers) {
  const std::string a = PlanToJson(MakePlan(), Hand());
  const std::string b = PlanToJson(MakePlan(), Hand());
  EXPECT_EQ(a, b);
  const Json json = Json::parse(a);
  EXPECT_EQ(json["format"], "dexplan-plan");
  EXPECT_EQ(json["version"], 1);
  EXPECT_EQ(json["hand"], "dexplan_four_finger");
  // Fixed key order, as documented.
  std::vector<std::string> keys;
  for (auto it = json.begin(); it != json.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "version", "problem", "planner", "seed",
                                            "hand", "regrasps", "statistics", "steps"}));
  const Json& regrasp = json["steps"][1];
  EXPECT_EQ(regrasp["type"], "regrasp");
  EXPECT_EQ(regrasp["finger"], "north");
  EXPECT_TRUE(regrasp["contacts"]["north"].is_null());
  EXPECT_EQ(regrasp["waypoints"][0]["q"]["south"].size(), 3u);
  EXPECT_EQ(json["steps"][0]["contacts"]["west"]["face"], 14);
}

TEST(PlanTest, SaveAndLoadFiles) {
  const auto file = std::filesystem::temp_directory_path() / "dexplan_plan_test.json";
  const Plan plan = MakePlan();
  SavePlan(plan, Hand(), file);
  const Plan back = LoadPlan(file, Hand());
  EXPECT_EQ(PlanToJson(back, Hand()), PlanToJson(plan, Hand()));
  std::filesystem::remove(file);
  try {
    LoadPlan(file, Hand());
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("dexplan_plan_test.json: cannot read"));
  }
  EXPECT_THROW(SavePlan(plan, Hand(), "/nonexistent-dir/plan.json"), InputError);
}

// Corrupts the JSON of `plan` with `edit` and expects an InputError whose message is
// exactly `plan.json: PATH: ...` with the given path and a text containing `what`.
void ExpectBad(const std::function<void(Json&)>& edit, const std::string& path,
               const std::string& what, const Plan& plan = MakePlan()) {
  Json json = Json::parse(PlanToJson(plan, Hand()));
  edit(json);
  try {
    PlanFromJson(json.dump(), Hand(), "plan.json");
    ADD_FAILURE() << "no exception for " << path;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("plan.json: " + path + ": ")) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(what)) << e.what();
  }
}

TEST(PlanTest, BadInputNamesTheJsonPath) {
  ExpectBad([](Json& j) { j["steps"][1]["waypoints"][0]["q"]["east"].erase(2); },
            "steps[1].waypoints[0].q.east", "expected 3 numbers");
  ExpectBad([](Json& j) { j["steps"][0]["waypoints"][2]["q"]["south"][1] = "x"; },
            "steps[0].waypoints[2].q.south", "expected 3 numbers");
  ExpectBad([](Json& j) { j["steps"][0]["waypoints"][1]["q"].erase("west"); },
            "steps[0].waypoints[1].q.west", "missing key");
  ExpectBad(
      [](Json& j) {
        j["steps"][0]["waypoints"][1]["q"]["thumb"] = {0, 0, 0};
      },
      "steps[0].waypoints[1].q.thumb", "unknown finger");
  ExpectBad([](Json& j) { j["steps"][1]["finger"] = "thumb"; }, "steps[1].finger",
            "unknown finger 'thumb'");
  ExpectBad([](Json& j) { j["steps"][1]["type"] = "teleport"; }, "steps[1].type",
            "expected `transfer` or `regrasp`");
  ExpectBad([](Json& j) { j["steps"][1]["waypoints"].erase(1); }, "steps[1].waypoints",
            "expected at least 2 waypoints");
  ExpectBad([](Json& j) { j["steps"][0].erase("contacts"); }, "steps[0].contacts", "missing key");
  ExpectBad([](Json& j) { j["steps"][0]["colour"] = "red"; }, "steps[0].colour", "unknown key");
  ExpectBad(
      [](Json& j) {
        j["steps"][0]["contacts"]["east"]["n_O"] = {0, 0, 2};
      },
      "steps[0].contacts.east.n_O", "expected a unit vector");
  ExpectBad([](Json& j) { j["steps"][1]["to"]["face"] = 1.5; }, "steps[1].to.face",
            "expected an integer");
  ExpectBad([](Json& j) { j["steps"][1]["contacts"]["north"] = j["steps"][1]["from"]; },
            "steps[1].contacts.north", "expected null");
  ExpectBad([](Json& j) { j["steps"][0]["waypoints"][0]["X_WO"]["rotation"][1][1] = 0.5; },
            "steps[0].waypoints[0].X_WO.rotation", "expected a rotation matrix");
  ExpectBad([](Json& j) { j["steps"][0]["waypoints"][0]["X_WO"]["translation"][0] = nullptr; },
            "steps[0].waypoints[0].X_WO.translation", "expected 3 numbers");
  ExpectBad([](Json& j) { j["version"] = 2; }, "version", "expected 1");
  ExpectBad([](Json& j) { j["format"] = "something"; }, "format", "expected 'dexplan-plan'");
  ExpectBad([](Json& j) { j["hand"] = "shadow_hand"; }, "hand", "expected 'dexplan_four_finger'");
  ExpectBad([](Json& j) { j["seed"] = -1; }, "seed", "expected an integer >= 0");
  ExpectBad([](Json& j) { j["regrasps"] = 3; }, "regrasps", "expected 1");
  ExpectBad([](Json& j) { j["statistics"]["nodes"] = -5; }, "statistics.nodes",
            "expected an integer in [0,");
  ExpectBad([](Json& j) { j["statistics"].erase("time_total"); }, "statistics.time_total",
            "missing key");
  // The plan-shape statistics: all four or none (plans from before them have none).
  ExpectBad([](Json& j) { j["statistics"].erase("start_goal_angle"); },
            "statistics.start_goal_angle", "missing key");
  ExpectBad([](Json& j) { j["statistics"]["short_transfers"] = -1; },
            "statistics.short_transfers", "expected an integer in [0,");
  ExpectBad([](Json& j) { j["steps"] = Json::object(); }, "steps", "expected a list");
  ExpectBad([](Json& j) { j["steps"][0] = 3; }, "steps[0]", "expected an object");
  ExpectBad([](Json& j) { j = Json::array(); }, "(root)", "expected an object");
}

TEST(PlanTest, APlanFromBeforeTheShapeStatisticsReads) {
  Json j = Json::parse(PlanToJson(MakePlan(), Hand()));
  for (const char* key : {"rotation_travelled", "start_goal_angle", "short_transfers",
                          "regrasps_lower_bound", "min_eps_l1", "min_friction",
                          "max_approach_angle"}) {
    j["statistics"].erase(key);
  }
  const Plan back = PlanFromJson(j.dump(), Hand(), "old.json");
  EXPECT_EQ(back.stats.regrasps, 1);
  EXPECT_EQ(back.stats.rotation_travelled, 0.0);
  EXPECT_EQ(back.stats.regrasps_lower_bound, 0);
  // A plan with a grasp that is not force closure at all: min_friction is infinite, null in
  // the file, and reads back as infinite.
  Plan open = MakePlan();
  open.stats.min_friction = std::numeric_limits<double>::infinity();
  const std::string text = PlanToJson(open, Hand());
  EXPECT_THAT(text, HasSubstr("\"min_friction\": null"));
  EXPECT_EQ(PlanFromJson(text, Hand(), "open.json").stats.min_friction,
            std::numeric_limits<double>::infinity());
}

// Without timings no clock reading is written, the cost time keys nor the points' times,
// and the costs still read back exactly.
TEST(PlanTest, CostHistoryWithoutTimingsHasNoTimes) {
  PlanJsonOptions no_timings;
  no_timings.timings = false;
  const std::string text = PlanToJson(MakePlan(), Hand(), no_timings);
  EXPECT_EQ(text.find("time"), std::string::npos) << text;
  const Json json = Json::parse(text);
  const Json& stats = json["statistics"];
  EXPECT_EQ(stats["cost_history"].size(), 3u);
  EXPECT_EQ(stats["cost_history"][2], Json::parse(R"({"cost": 0.5})"));
  const Plan back = PlanFromJson(text, Hand(), "plan.json");
  EXPECT_EQ(back.stats.first_cost, 5.0 / 3.0);
  EXPECT_EQ(back.stats.final_cost, 0.5);
  EXPECT_EQ(back.stats.optimise_rounds, 4);
  EXPECT_EQ(back.stats.first_cost_time, 0.0);
  EXPECT_EQ(back.stats.final_cost_time, 0.0);
  ASSERT_EQ(back.stats.cost_history.size(), 3u);
  EXPECT_EQ(back.stats.cost_history[1].cost, 1.0 + 1e-13);
  EXPECT_EQ(back.stats.cost_history[1].time, 0.0);
  EXPECT_EQ(PlanToJson(back, Hand(), no_timings), text);
  // With timings, the keys in their order and each point's time before its cost.
  const Json timed = Json::parse(PlanToJson(MakePlan(), Hand()))["statistics"];
  std::vector<std::string> keys;
  for (auto it = timed.begin(); it != timed.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(std::vector<std::string>(keys.end() - 6, keys.end()),
            (std::vector<std::string>{"first_cost", "first_cost_time", "final_cost",
                                      "final_cost_time", "optimise_rounds", "cost_history"}));
  EXPECT_EQ(timed["cost_history"][0].begin().key(), "time");
  // The statistics line of the benchmark's run records round-trips the same way.
  const PlanStatistics line =
      PlanStatisticsFromJson(PlanStatisticsToJson(MakePlan().stats), "record");
  ASSERT_EQ(line.cost_history.size(), 3u);
  EXPECT_EQ(line.cost_history[2].time, 2.0 / 3.0 + 1.0);
  EXPECT_EQ(line.final_cost_time, 2.0 / 3.0 + 1.0);
}

TEST(PlanTest, APlanFromBeforeTheCostStatisticsReads) {
  for (const bool timings : {true, false}) {
    PlanJsonOptions options;
    options.timings = timings;
    Json j = Json::parse(PlanToJson(MakePlan(), Hand(), options));
    for (const char* key : {"first_cost", "first_cost_time", "final_cost", "final_cost_time",
                            "optimise_rounds", "cost_history"}) {
      j["statistics"].erase(key);
    }
    const Plan back = PlanFromJson(j.dump(), Hand(), "old.json");
    EXPECT_EQ(back.stats.regrasps, 1);
    EXPECT_EQ(back.stats.first_cost, 0.0);
    EXPECT_EQ(back.stats.final_cost, 0.0);
    EXPECT_EQ(back.stats.optimise_rounds, 0);
    EXPECT_TRUE(back.stats.cost_history.empty());
  }
  // With the times, the two cost times may be left out (both); the points then have none.
  Json j = Json::parse(PlanToJson(MakePlan(), Hand()));
  j["statistics"].erase("first_cost_time");
  j["statistics"].erase("final_cost_time");
  for (Json& point : j["statistics"]["cost_history"]) point.erase("time");
  const Plan back = PlanFromJson(j.dump(), Hand(), "plan.json");
  EXPECT_EQ(back.stats.time_total, MakePlan().stats.time_total);
  EXPECT_EQ(back.stats.first_cost_time, 0.0);
  EXPECT_EQ(back.stats.final_cost, 0.5);
}

TEST(PlanTest, PartialCostStatisticsAreRejected) {
  // The group: all of first_cost, final_cost, optimise_rounds and cost_history, or none.
  for (const char* key : {"first_cost", "final_cost", "optimise_rounds", "cost_history"}) {
    ExpectBad([&](Json& j) { j["statistics"].erase(key); }, std::string("statistics.") + key,
              "missing key");
  }
  ExpectBad([](Json& j) { j["statistics"]["optimise_rounds"] = -1; },
            "statistics.optimise_rounds", "expected an integer in [0,");
  ExpectBad([](Json& j) { j["statistics"]["final_cost"] = nullptr; }, "statistics.final_cost",
            "expected a finite number");
  ExpectBad([](Json& j) { j["statistics"]["cost_history"] = 3; }, "statistics.cost_history",
            "expected a list");
  ExpectBad([](Json& j) { j["statistics"]["cost_history"][1].erase("cost"); },
            "statistics.cost_history[1].cost", "missing key");
  // The cost times: both or neither, and the points' times with them.
  ExpectBad([](Json& j) { j["statistics"].erase("final_cost_time"); },
            "statistics.final_cost_time", "missing key");
  ExpectBad([](Json& j) { j["statistics"]["cost_history"][0].erase("time"); },
            "statistics.cost_history[0].time", "missing key");
  ExpectBad(
      [](Json& j) {
        j["statistics"].erase("first_cost_time");
        j["statistics"].erase("final_cost_time");
      },
      "statistics.cost_history[0].time", "unknown key");
  // No cost time in a plan without the other times.
  ExpectBad(
      [](Json& j) {
        for (const char* key : {"time_total", "time_graph", "time_sampling", "time_search",
                                "time_decompose", "time_minimise", "time_smooth",
                                "time_validate"}) {
          j["statistics"].erase(key);
        }
      },
      "statistics.first_cost_time", "a plan without the other times");
  // The cost times without the rest of the group.
  ExpectBad(
      [](Json& j) {
        for (const char* key : {"first_cost", "final_cost", "optimise_rounds", "cost_history"}) {
          j["statistics"].erase(key);
        }
      },
      "statistics.first_cost", "missing key");
}

// A goal with a grasp (east and west; north and south free) and an exact region.
PlanGoal GraspGoal() {
  PlanGoal goal;
  goal.X_WO = MakePose(Eigen::Vector3d(1.0 / 3.0, -0.1 - 0.2, 0.085 + 1e-17),
                       Eigen::Vector3d(std::acos(-1.0), 0.1, -2.0 / 7.0));
  goal.grasp.resize(Hand().num_fingers());
  goal.grasp[Hand().FindFinger("east")] = Point(0.035 / 3.0, 1e-3 / 7.0, -0.02, 77);
  goal.grasp[Hand().FindFinger("west")] = Point(-0.1 - 0.2, std::sqrt(2.0) * 1e-2, 0.01, -1);
  return goal;
}

// A goal with no grasp and a region with a free axis.
PlanGoal RegionGoal() {
  PlanGoal goal;
  goal.X_WO = MakePose(Eigen::Vector3d(0.0, 0.0, 0.085), Eigen::Vector3d(0.0, std::sqrt(0.5), 0.0));
  goal.region.position_tolerance = 0.005 / 3.0;
  goal.region.orientation_tolerance = 10.0 * std::acos(-1.0) / 180.0;
  goal.region.free_axis = Eigen::Vector3d(1.0, 2.0, -3.0).normalized();
  return goal;
}

void ExpectSameGoal(const PlanGoal& a, const PlanGoal& b) {
  EXPECT_EQ(a.X_WO.matrix(), b.X_WO.matrix());
  EXPECT_EQ(a.region.position_tolerance, b.region.position_tolerance);
  EXPECT_EQ(a.region.orientation_tolerance, b.region.orientation_tolerance);
  EXPECT_EQ(a.region.free_axis, b.region.free_axis);
  ASSERT_EQ(a.grasp.size(), b.grasp.size());
  for (std::size_t f = 0; f < a.grasp.size(); ++f) {
    ASSERT_EQ(a.grasp[f].has_value(), b.grasp[f].has_value()) << f;
    if (a.grasp[f]) ExpectSamePoint(*a.grasp[f], *b.grasp[f]);
  }
}

TEST(PlanTest, GoalRoundTripIsBitExact) {
  for (const PlanGoal& goal : {GraspGoal(), RegionGoal()}) {
    Plan plan = MakePlan();
    plan.goal = goal;
    const std::string text = PlanToJson(plan, Hand());
    const Plan back = PlanFromJson(text, Hand(), "plan.json");
    ASSERT_TRUE(back.goal.has_value());
    ExpectSameGoal(*back.goal, goal);
    EXPECT_TRUE(GoalDifferences(*back.goal, goal, Hand()).empty());
    EXPECT_EQ(PlanToJson(back, Hand()), text);
  }
  // The documented form: after `hand`, the pose as waypoints write it, the grasp a finger map
  // (null for a free finger) or null for any grasp, the region always written.
  Plan plan = MakePlan();
  plan.goal = GraspGoal();
  Json json = Json::parse(PlanToJson(plan, Hand()));
  std::vector<std::string> keys;
  for (auto it = json.begin(); it != json.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "version", "problem", "planner", "seed",
                                            "hand", "goal", "regrasps", "statistics", "steps"}));
  const Json& goal = json["goal"];
  keys.clear();
  for (auto it = goal.begin(); it != goal.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"object_pose", "grasp", "region"}));
  EXPECT_EQ(goal["object_pose"]["translation"][0], 1.0 / 3.0);
  EXPECT_EQ(goal["grasp"]["east"]["face"], 77);
  EXPECT_TRUE(goal["grasp"]["north"].is_null());
  EXPECT_EQ(goal["region"], Json::parse(R"({"position_tolerance": 0.0,
      "orientation_tolerance": 0.0, "free_axis": [0.0, 0.0, 0.0]})"));
  plan.goal = RegionGoal();
  json = Json::parse(PlanToJson(plan, Hand()));
  EXPECT_TRUE(json["goal"]["grasp"].is_null());
  EXPECT_EQ(json["goal"]["region"]["free_axis"][2], RegionGoal().region.free_axis.z());
}

TEST(PlanTest, APlanFromBeforeTheGoalRecordReads) {
  const std::string text = PlanToJson(MakePlan(), Hand());
  EXPECT_EQ(text.find("\"goal\""), std::string::npos);
  const Plan back = PlanFromJson(text, Hand(), "old.json");
  EXPECT_FALSE(back.goal.has_value());
  EXPECT_EQ(back.steps.size(), 2u);
  EXPECT_EQ(PlanToJson(back, Hand()), text);
}

// ExpectBad() with `edit` applied to the `goal` of MakePlan() with the grasp goal.
void ExpectBadGoal(const std::function<void(Json&)>& edit, const std::string& path,
                   const std::string& what) {
  Plan plan = MakePlan();
  plan.goal = GraspGoal();
  ExpectBad([&](Json& j) { edit(j["goal"]); }, path, what, plan);
}

TEST(PlanTest, BadGoalNamesTheKey) {
  ExpectBadGoal([](Json& g) { g = 3; }, "goal", "expected an object");
  ExpectBadGoal([](Json& g) { g.erase("object_pose"); }, "goal.object_pose", "missing key");
  ExpectBadGoal([](Json& g) { g.erase("region"); }, "goal.region", "missing key");
  ExpectBadGoal([](Json& g) { g.erase("grasp"); }, "goal.grasp", "missing key");
  ExpectBadGoal([](Json& g) { g["pose"] = g["object_pose"]; }, "goal.pose", "unknown key");
  ExpectBadGoal([](Json& g) { g["object_pose"]["rotation"][0][0] = 2.0; },
                "goal.object_pose.rotation", "expected a rotation matrix");
  ExpectBadGoal([](Json& g) { g["grasp"]["thumb"] = nullptr; }, "goal.grasp.thumb",
                "unknown finger");
  ExpectBadGoal([](Json& g) { g["grasp"].erase("south"); }, "goal.grasp.south", "missing key");
  ExpectBadGoal([](Json& g) { g["grasp"]["east"]["n_O"] = {0, 0, 0.5}; }, "goal.grasp.east.n_O",
                "expected a unit vector");
  ExpectBadGoal(
      [](Json& g) {
        for (auto& [finger, contact] : g["grasp"].items()) contact = nullptr;
      },
      "goal.grasp", "expected a contact for at least one finger");
  ExpectBadGoal([](Json& g) { g["region"]["position_tolerance"] = -1e-3; },
                "goal.region.position_tolerance", "expected a number >= 0 (m)");
  ExpectBadGoal([](Json& g) { g["region"]["orientation_tolerance"] = 3.2; },
                "goal.region.orientation_tolerance", "expected a number in [0, pi] (rad)");
  ExpectBadGoal([](Json& g) { g["region"]["orientation_tolerance"] = "10 deg"; },
                "goal.region.orientation_tolerance", "expected a finite number");
  ExpectBadGoal([](Json& g) { g["region"]["free_axis"] = {0, 0, 2}; }, "goal.region.free_axis",
                "expected [0, 0, 0] (no free axis) or a unit vector");
  ExpectBadGoal([](Json& g) { g["region"]["free_axis"] = {0, 1}; }, "goal.region.free_axis",
                "expected 3 numbers");
  ExpectBadGoal([](Json& g) { g["region"]["colour"] = 1; }, "goal.region.colour", "unknown key");
}

TEST(PlanTest, GoalOfAProblem) {
  // The seed's sphere task: a grasp of every finger, an exact region.
  const Problem sphere = test::SeedProblem("sphere_reorientation");
  const PlanGoal with_grasp = GoalOf(sphere);
  EXPECT_EQ(with_grasp.X_WO.matrix(), sphere.X_WO_goal.matrix());
  EXPECT_TRUE(with_grasp.region.exact());
  ASSERT_EQ(with_grasp.grasp.size(), static_cast<std::size_t>(sphere.hand.num_fingers()));
  for (const Contact& c : sphere.goal_grasp.contacts) {
    ASSERT_TRUE(with_grasp.grasp[c.finger].has_value());
    EXPECT_EQ(with_grasp.grasp[c.finger]->p_OS, c.point.p_OS);
  }
  // The goal as a person states it: no grasp, a region.
  const Problem region = LoadProblem(std::string(DEXPLAN_SOURCE_DIR) +
                                     "/tests/data/problems/sphere_any_grasp_goal_region.yaml");
  const PlanGoal any_grasp = GoalOf(region);
  EXPECT_TRUE(any_grasp.grasp.empty());
  EXPECT_EQ(any_grasp.region.position_tolerance, 0.005);
  EXPECT_EQ(any_grasp.region.orientation_tolerance, region.goal_region.orientation_tolerance);
  EXPECT_GT(any_grasp.region.orientation_tolerance, 0.17);
}

TEST(PlanTest, GoalDifferencesNameWhatDiffers) {
  const PlanGoal goal = GraspGoal();
  EXPECT_TRUE(GoalDifferences(goal, goal, Hand()).empty());
  // Within 1e-9 is the same goal.
  PlanGoal close = goal;
  close.X_WO.translation().x() += 5e-10;
  close.grasp[Hand().FindFinger("east")]->p_OS.y() += 5e-10;
  EXPECT_TRUE(GoalDifferences(close, goal, Hand()).empty());

  PlanGoal moved = goal;
  moved.X_WO.translation().z() += 0.003;
  EXPECT_THAT(GoalDifferences(moved, goal, Hand()),
              ::testing::ElementsAre(HasSubstr("object pose 0.003 m and 0 rad")));
  PlanGoal turned = goal;
  turned.X_WO.rotate(Eigen::AngleAxisd(2e-9, Eigen::Vector3d::UnitX()));
  EXPECT_THAT(GoalDifferences(turned, goal, Hand()),
              ::testing::ElementsAre(HasSubstr("and 2e-09 rad from the problem's")));

  PlanGoal widened = goal;
  widened.region.free_axis = Eigen::Vector3d::UnitZ();
  EXPECT_THAT(GoalDifferences(widened, goal, Hand()),
              ::testing::ElementsAre("region position_tolerance 0 m, orientation_tolerance 0 "
                                     "rad, free_axis [0, 0, 1], the problem's exact"));

  PlanGoal swapped = goal;
  std::swap(swapped.grasp[Hand().FindFinger("east")], swapped.grasp[Hand().FindFinger("north")]);
  EXPECT_THAT(GoalDifferences(swapped, goal, Hand()),
              ::testing::ElementsAre(HasSubstr("east free, the problem's on [0.0116667, "),
                                     HasSubstr("north on [0.0116667, ")));
  EXPECT_THAT(GoalDifferences(swapped, goal, Hand())[1], HasSubstr("the problem's free"));

  PlanGoal any = goal;
  any.grasp.clear();
  EXPECT_THAT(GoalDifferences(any, goal, Hand()),
              ::testing::ElementsAre("any grasp, the problem's a given grasp"));
  EXPECT_THAT(GoalDifferences(goal, any, Hand()),
              ::testing::ElementsAre("a given grasp, the problem's any grasp"));
  // Everything at once, in the order pose, region, grasp.
  EXPECT_EQ(GoalDifferences(RegionGoal(), goal, Hand()).size(), 3u);
}

TEST(PlanTest, NotJsonAtAll) {
  try {
    PlanFromJson("{\"format\": ", Hand(), "broken.json");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken.json: invalid JSON"));
  }
}

}  // namespace
}  // namespace dexplan
