// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner_options_io.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/option_table.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;

DmpPlannerOptions FromText(const std::string& text) {
  return ReadDmpPlannerOptions(ConfigNode::LoadString(text, "opts.yaml"));
}

std::string ErrorOf(const std::string& text) {
  try {
    FromText(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlannerOptionsIoTest, EmptyMappingGivesTheDefaults) {
  const DmpPlannerOptions defaults;
  const DmpPlannerOptions read = FromText("{}");
  EXPECT_EQ(read.alpha_start, defaults.alpha_start);
  EXPECT_EQ(read.neighbors, defaults.neighbors);
  EXPECT_EQ(read.validity.contact.mu, defaults.validity.contact.mu);
  EXPECT_EQ(read.local.finger_motion.max_iterations,
            defaults.local.finger_motion.max_iterations);
}

TEST(PlannerOptionsIoTest, ReadsTopLevelAndNestedFields) {
  const DmpPlannerOptions o = FromText(R"(
alpha_start: 0.9
neighbors: 5
keep_partial_connections: false
decomposition: dichotomic
metric: {length_scale: 0.05}
validity:
  contact: {type: soft_finger, mu: 0.5, cone_edges: 6, torsional_friction: 0.001}
  force_closure: {lp: {max_iterations: 300}}
  ik: {max_restarts: 3}
  ik_fallback: never
local:
  resolution: {rotation_step: 0.01, max_steps: 100}
  finger_motion: {max_iterations: 500, simplification: full}
projection: {chart: tangent_plane, max_iterations: 50, return_feasible_samples: false}
)");
  EXPECT_EQ(o.alpha_start, 0.9);
  EXPECT_EQ(o.neighbors, 5);
  EXPECT_FALSE(o.keep_partial_connections);
  EXPECT_EQ(o.decomposition, DecompositionMethod::kDichotomic);
  EXPECT_EQ(o.metric.length_scale, 0.05);
  EXPECT_EQ(o.metric.contact_weight, NodeMetric{}.contact_weight);  // untouched sibling
  EXPECT_EQ(o.validity.contact.type, ContactType::kSoftFinger);
  EXPECT_EQ(o.validity.contact.mu, 0.5);
  EXPECT_EQ(o.validity.contact.cone_edges, 6);
  EXPECT_EQ(o.validity.contact.torsional_friction, 0.001);
  EXPECT_EQ(o.validity.force_closure.lp.max_iterations, 300);
  EXPECT_EQ(o.validity.ik.max_restarts, 3);
  EXPECT_EQ(o.validity.ik_fallback, ValidityOptions::IkFallback::kNever);
  EXPECT_EQ(o.local.resolution.rotation_step, 0.01);
  EXPECT_EQ(o.local.resolution.max_steps, 100);
  EXPECT_EQ(o.local.finger_motion.max_iterations, 500);
  EXPECT_EQ(o.local.finger_motion.simplification, FingerMotionOptions::Simplification::kFull);
  EXPECT_EQ(o.projection.chart, SurfaceChart::kTangentPlane);
  EXPECT_EQ(o.projection.max_iterations, 50);
  EXPECT_FALSE(o.projection.return_feasible_samples);
}

TEST(PlannerOptionsIoTest, AbsentKeysKeepTheBase) {
  DmpPlannerOptions base;
  base.max_nodes = 77;
  base.validity.contact.mu = 0.3;
  const DmpPlannerOptions o =
      ReadDmpPlannerOptions(ConfigNode::LoadString("validity: {ik_tolerance: 1e-5}", "x"), base);
  EXPECT_EQ(o.max_nodes, 77);
  EXPECT_EQ(o.validity.contact.mu, 0.3);
  EXPECT_EQ(o.validity.ik_tolerance, 1e-5);
}

TEST(PlannerOptionsIoTest, UnknownKeyNamesFileLineAndKey) {
  const std::string message = ErrorOf("alpha_start: 0.9\nlocal:\n  lift_hieght: 0.02\n");
  EXPECT_THAT(message, HasSubstr("opts.yaml:3"));
  EXPECT_THAT(message, HasSubstr("'lift_hieght'"));
  EXPECT_THAT(message, HasSubstr("lift_height"));  // lists the allowed keys
  EXPECT_THAT(ErrorOf("bogus: 1\n"), HasSubstr("opts.yaml:1"));
}

TEST(PlannerOptionsIoTest, WrongTypesAndNamesAreErrors) {
  EXPECT_THAT(ErrorOf("neighbors: many\n"), HasSubstr("neighbors"));
  EXPECT_THAT(ErrorOf("decomposition: greedy\n"), HasSubstr("one of lazy, dichotomic"));
  EXPECT_THAT(ErrorOf("validity: 3\n"), HasSubstr("a mapping of options"));
  EXPECT_THAT(ErrorOf("validity: {contact: {type: sticky}}\n"), HasSubstr("sticky"));
  EXPECT_THAT(ErrorOf("- 1\n- 2\n"), HasSubstr("a mapping of planner options"));
}

TEST(PlannerOptionsIoTest, OutOfRangeValuesFailValidation) {
  EXPECT_THAT(ErrorOf("alpha_start: 1.5\n"), HasSubstr("alpha_start"));
  EXPECT_THAT(ErrorOf("max_nodes: 1\n"), HasSubstr("max_nodes"));
  EXPECT_THAT(ErrorOf("projection: {max_iterations: 0}\n"), HasSubstr("max_iterations"));
  EXPECT_THAT(ErrorOf("projection: {max_iterations: 0}\n"), HasSubstr("opts.yaml"));
  EXPECT_THAT(ErrorOf("validity: {contact: {mu: -1}}\n"), HasSubstr("mu"));
  EXPECT_THAT(ErrorOf("metric: {contact_weight: -0.5}\n"), HasSubstr("metric.contact_weight"));
  EXPECT_THAT(ErrorOf("metric: {length_scale: -1}\n"), HasSubstr("metric.length_scale"));
  EXPECT_THAT(ErrorOf("metric: {length_scale: .nan}\n"), HasSubstr("metric.length_scale"));
}

TEST(PlannerOptionsIoTest, OutOfRangeValuesNameFileLineAndKeyPath) {
  EXPECT_EQ(ErrorOf("validity:\n  ik: {max_iterations: 0}\n"),
            "opts.yaml:2: validity.ik.max_iterations: expected an integer >= 1, got '0'");
  EXPECT_EQ(ErrorOf("alpha_start: 1.5\n"),
            "opts.yaml:1: alpha_start: expected a number in (0, 1), got '1.5'");
  EXPECT_EQ(ErrorOf("projection: {tolerance: -1}\n"),
            "opts.yaml:1: projection.tolerance: expected a finite number > 0, got '-1'");
  // A rule between fields: the file and the key path.
  EXPECT_EQ(ErrorOf("validity: {ik: {initial_damping: 0.5, max_damping: 0.1}}\n"),
            "opts.yaml: validity.ik.max_damping: expected a value >= initial_damping (0.5), "
            "got 0.1");
  // A nested node (as in a bench file) keeps its own key path.
  const ConfigNode bench =
      ConfigNode::LoadString("sets:\n  fast:\n    local: {lift_height: 0}\n", "b.yaml");
  try {
    ReadDmpPlannerOptions(bench.Child("sets").Child("fast"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "b.yaml:3: sets.fast.local.lift_height: expected a positive distance (m), got '0'");
  }
}

TEST(PlannerOptionsIoTest, ValidateNamesTheFullKeyPath) {
  DmpPlannerOptions o;
  o.validity.ik.max_iterations = 0;
  try {
    o.Validate();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "planner.validity.ik.max_iterations: expected an integer >= 1, got 0");
  }
  o = {};
  o.projection.max_iterations = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.metric.length_scale = std::nan("");
  EXPECT_THROW(o.Validate(), InputError);
}

TEST(PlannerOptionsIoTest, EveryIkFieldIsSettable) {
  const DmpPlannerOptions o = FromText(
      "validity: {ik: {quick_out_of_reach: false, fallback_max_residual: .inf, "
      "ipopt_warm_start: false}}\n");
  EXPECT_FALSE(o.validity.ik.quick_out_of_reach);
  EXPECT_FALSE(o.validity.ik.ipopt_warm_start);
  EXPECT_EQ(o.validity.ik.fallback_max_residual, std::numeric_limits<double>::infinity());
}

TEST(PlannerOptionsIoTest, InfinityReadsWhereTheFieldAcceptsIt) {
  EXPECT_EQ(FromText("smoothing_time: 2.5\n").smoothing_time, 2.5);
  EXPECT_EQ(FromText("smoothing_time: .inf\n").smoothing_time,
            std::numeric_limits<double>::infinity());
  EXPECT_THAT(ErrorOf("smoothing_time: -.inf\n"), HasSubstr("smoothing_time: expected"));
  EXPECT_THAT(ErrorOf("alpha_half_life: .inf\n"),
              HasSubstr("alpha_half_life: expected a finite number, got '.inf'"));
}

// Every field of the table, with every value changed from its default where the type allows,
// through WriteDmpPlannerOptions() and back.
TEST(PlannerOptionsIoTest, WrittenOptionsReadBackToTheSameValues) {
  const auto& table = DmpPlannerOptionsTable();
  const DmpPlannerOptions defaults;
  const DmpPlannerOptions read_defaults = FromText(WriteDmpPlannerOptions(defaults));
  EXPECT_EQ(table.FirstDifference(read_defaults, defaults), "");

  DmpPlannerOptions o;
  o.alpha_start = 0.1 + 0.2;
  o.alpha_half_life = 1.0 / 3.0;
  o.keep_partial_connections = false;
  o.decomposition = DecompositionMethod::kDichotomic;
  o.smoothing_time = 1e-300;
  o.tune_allocator = false;
  o.metric.length_scale = 0.0;
  o.validity.contact.type = ContactType::kSoftFinger;
  o.validity.force_closure.lp.pivot_tolerance = 2.5e-13;
  o.validity.ik.quick_out_of_reach = false;
  o.validity.ik.fallback_max_residual = std::numeric_limits<double>::infinity();
  o.validity.ik_fallback = ValidityOptions::IkFallback::kAlways;
  o.local.resolution.max_steps = 7;
  o.local.finger_motion.simplification = FingerMotionOptions::Simplification::kNone;
  o.projection.chart = SurfaceChart::kTangentPlane;
  o.projection.return_feasible_samples = false;
  const DmpPlannerOptions read = FromText(WriteDmpPlannerOptions(o));
  EXPECT_EQ(table.FirstDifference(read, o), "");
  EXPECT_NE(table.FirstDifference(read, defaults), "");
  // The written text has one line per field of the table (and one per nested struct).
  std::istringstream lines(WriteDmpPlannerOptions(o));
  std::size_t leaves = 0;
  for (std::string line; std::getline(lines, line);) leaves += line.ends_with(":") ? 0 : 1;
  EXPECT_EQ(leaves, table.KeyPaths().size());
}

// docs/bench-format.md lists every option with its default.
TEST(PlannerOptionsIoTest, TheDocumentedOptionsAreTheDefaults) {
  std::ifstream in(DEXPLAN_SOURCE_DIR "/docs/bench-format.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  const std::size_t section = text.find("## Planner options");
  ASSERT_NE(section, std::string::npos);
  const std::size_t begin = text.find("```yaml\n", section);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = text.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const std::string yaml = text.substr(begin + 8, end - begin - 8);
  const DmpPlannerOptions documented = FromText(yaml);
  EXPECT_EQ(DmpPlannerOptionsTable().FirstDifference(documented, DmpPlannerOptions{}), "");
  for (const std::string& path : DmpPlannerOptionsTable().KeyPaths()) {
    const std::string leaf = path.substr(path.rfind('.') + 1);
    EXPECT_NE(yaml.find(leaf + ":"), std::string::npos) << path << " is not documented";
  }
}

TEST(PlannerOptionsIoTest, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadDmpPlannerOptions("/nonexistent/opts.yaml"), InputError);
}

}  // namespace
}  // namespace dexplan
