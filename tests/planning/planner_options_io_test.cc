// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner_options_io.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"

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

TEST(PlannerOptionsIoTest, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadDmpPlannerOptions("/nonexistent/opts.yaml"), InputError);
}

}  // namespace
}  // namespace dexplan
