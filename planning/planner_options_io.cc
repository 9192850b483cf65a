// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner_options_io.h"

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "core/errors.h"

namespace dexplan {
namespace {

void Read(const ConfigNode& node, std::string_view key, double* value) {
  if (const auto child = node.Find(key)) *value = child->AsDouble();
}

void Read(const ConfigNode& node, std::string_view key, int* value) {
  if (const auto child = node.Find(key)) *value = child->AsInt();
}

void Read(const ConfigNode& node, std::string_view key, bool* value) {
  if (const auto child = node.Find(key)) *value = child->AsBool();
}

// An enum by its lower-case name.
template <typename Enum>
void ReadEnum(const ConfigNode& node, std::string_view key,
              std::initializer_list<std::pair<std::string_view, Enum>> names, Enum* value) {
  const auto child = node.Find(key);
  if (!child) return;
  const std::string name = child->AsString();
  std::string allowed;
  for (const auto& [n, v] : names) {
    if (n == name) {
      *value = v;
      return;
    }
    allowed += (allowed.empty() ? "" : ", ") + std::string(n);
  }
  child->Fail("one of " + allowed);
}

// A nested options mapping: calls read(child) when `key` is present.
template <typename Reader>
void ReadMap(const ConfigNode& node, std::string_view key, Reader read) {
  const auto child = node.Find(key);
  if (!child || child->IsNull()) return;
  if (!child->IsMap()) child->Fail("a mapping of options");
  read(*child);
}

void ReadLp(const ConfigNode& node, DenseLpOptions* o) {
  node.ExpectKeys({"max_iterations", "feasibility_tolerance", "optimality_tolerance",
                   "pivot_tolerance", "degenerate_pivots_before_bland"});
  Read(node, "max_iterations", &o->max_iterations);
  Read(node, "feasibility_tolerance", &o->feasibility_tolerance);
  Read(node, "optimality_tolerance", &o->optimality_tolerance);
  Read(node, "pivot_tolerance", &o->pivot_tolerance);
  Read(node, "degenerate_pivots_before_bland", &o->degenerate_pivots_before_bland);
}

void ReadContact(const ConfigNode& node, ContactModelOptions* o) {
  node.ExpectKeys({"type", "mu", "cone_edges", "torsional_friction"});
  if (const auto type = node.Find("type")) {
    o->type = ParseContactType(type->AsString(), type->Where());
  }
  Read(node, "mu", &o->mu);
  Read(node, "cone_edges", &o->cone_edges);
  Read(node, "torsional_friction", &o->torsional_friction);
}

void ReadForceClosure(const ConfigNode& node, ForceClosureOptions* o) {
  node.ExpectKeys({"margin_tolerance", "rank_tolerance", "lp"});
  Read(node, "margin_tolerance", &o->margin_tolerance);
  Read(node, "rank_tolerance", &o->rank_tolerance);
  ReadMap(node, "lp", [&](const ConfigNode& n) { ReadLp(n, &o->lp); });
}

void ReadIk(const ConfigNode& node, FingerIkOptions* o) {
  node.ExpectKeys({"tolerance", "max_iterations", "max_restarts", "initial_damping",
                   "max_damping", "max_step", "descent_damping", "ipopt_max_iterations",
                   "ipopt_warm_start", "fallback_max_residual"});
  Read(node, "tolerance", &o->tolerance);
  Read(node, "max_iterations", &o->max_iterations);
  Read(node, "max_restarts", &o->max_restarts);
  Read(node, "initial_damping", &o->initial_damping);
  Read(node, "max_damping", &o->max_damping);
  Read(node, "max_step", &o->max_step);
  Read(node, "descent_damping", &o->descent_damping);
  Read(node, "ipopt_max_iterations", &o->ipopt_max_iterations);
  Read(node, "ipopt_warm_start", &o->ipopt_warm_start);
  Read(node, "fallback_max_residual", &o->fallback_max_residual);
}

void ReadValidity(const ConfigNode& node, ValidityOptions* o) {
  node.ExpectKeys({"contact", "force_closure", "ik", "ik_tolerance", "ik_fallback",
                   "max_approach_angle"});
  ReadMap(node, "contact", [&](const ConfigNode& n) { ReadContact(n, &o->contact); });
  ReadMap(node, "force_closure",
          [&](const ConfigNode& n) { ReadForceClosure(n, &o->force_closure); });
  ReadMap(node, "ik", [&](const ConfigNode& n) { ReadIk(n, &o->ik); });
  Read(node, "ik_tolerance", &o->ik_tolerance);
  ReadEnum(node, "ik_fallback",
           {{"never", ValidityOptions::IkFallback::kNever},
            {"redundant_fingers", ValidityOptions::IkFallback::kRedundantFingers},
            {"always", ValidityOptions::IkFallback::kAlways}},
           &o->ik_fallback);
  Read(node, "max_approach_angle", &o->max_approach_angle);
}

void ReadResolution(const ConfigNode& node, PathResolution* o) {
  node.ExpectKeys({"contact_step", "translation_step", "rotation_step", "fingertip_step",
                   "max_steps"});
  Read(node, "contact_step", &o->contact_step);
  Read(node, "translation_step", &o->translation_step);
  Read(node, "rotation_step", &o->rotation_step);
  Read(node, "fingertip_step", &o->fingertip_step);
  Read(node, "max_steps", &o->max_steps);
}

void ReadFingerMotion(const ConfigNode& node, FingerMotionOptions* o) {
  node.ExpectKeys({"max_iterations", "resolution", "simplification"});
  Read(node, "max_iterations", &o->max_iterations);
  Read(node, "resolution", &o->resolution);
  ReadEnum(node, "simplification",
           {{"none", FingerMotionOptions::Simplification::kNone},
            {"shortcut", FingerMotionOptions::Simplification::kShortcut},
            {"full", FingerMotionOptions::Simplification::kFull}},
           &o->simplification);
}

void ReadLocal(const ConfigNode& node, LocalPlannerOptions* o) {
  node.ExpectKeys({"resolution", "lift_height", "finger_motion"});
  ReadMap(node, "resolution", [&](const ConfigNode& n) { ReadResolution(n, &o->resolution); });
  Read(node, "lift_height", &o->lift_height);
  ReadMap(node, "finger_motion",
          [&](const ConfigNode& n) { ReadFingerMotion(n, &o->finger_motion); });
}

void ReadProjection(const ConfigNode& node, GsProjectionOptions* o) {
  node.ExpectKeys({"translation_weight", "rotation_weight", "contact_weight", "joint_weight",
                   "radial_chart_radius", "tangent_chart_radius", "chart", "tolerance",
                   "max_iterations", "return_feasible_samples"});
  Read(node, "translation_weight", &o->translation_weight);
  Read(node, "rotation_weight", &o->rotation_weight);
  Read(node, "contact_weight", &o->contact_weight);
  Read(node, "joint_weight", &o->joint_weight);
  Read(node, "radial_chart_radius", &o->radial_chart_radius);
  Read(node, "tangent_chart_radius", &o->tangent_chart_radius);
  ReadEnum(node, "chart",
           {{"auto", SurfaceChart::kAuto},
            {"radial", SurfaceChart::kRadial},
            {"tangent_plane", SurfaceChart::kTangentPlane}},
           &o->chart);
  Read(node, "tolerance", &o->tolerance);
  Read(node, "max_iterations", &o->max_iterations);
  Read(node, "return_feasible_samples", &o->return_feasible_samples);
}

void ReadMetric(const ConfigNode& node, NodeMetric* o) {
  node.ExpectKeys({"length_scale", "contact_weight"});
  Read(node, "length_scale", &o->length_scale);
  Read(node, "contact_weight", &o->contact_weight);
}

}  // namespace

DmpPlannerOptions ReadDmpPlannerOptions(const ConfigNode& node, const DmpPlannerOptions& base) {
  DmpPlannerOptions o = base;
  if (node.IsNull()) return o;
  if (!node.IsMap()) node.Fail("a mapping of planner options");
  node.ExpectKeys({"alpha_start", "alpha_end", "alpha_half_life", "neighbors",
                   "max_connection_distance", "connect_neighbors", "keep_partial_connections",
                   "position_margin", "contact_cone_angle", "max_nodes", "regrasp_cost",
                   "decomposition", "min_decomposition_fraction", "smoothing_attempts",
                   "smoothing_window", "smoothing_time", "tune_allocator", "metric", "validity",
                   "local", "projection"});
  Read(node, "alpha_start", &o.alpha_start);
  Read(node, "alpha_end", &o.alpha_end);
  Read(node, "alpha_half_life", &o.alpha_half_life);
  Read(node, "neighbors", &o.neighbors);
  Read(node, "max_connection_distance", &o.max_connection_distance);
  Read(node, "connect_neighbors", &o.connect_neighbors);
  Read(node, "keep_partial_connections", &o.keep_partial_connections);
  Read(node, "position_margin", &o.position_margin);
  Read(node, "contact_cone_angle", &o.contact_cone_angle);
  Read(node, "max_nodes", &o.max_nodes);
  Read(node, "regrasp_cost", &o.regrasp_cost);
  ReadEnum(node, "decomposition",
           {{"lazy", DecompositionMethod::kLazy},
            {"dichotomic", DecompositionMethod::kDichotomic}},
           &o.decomposition);
  Read(node, "min_decomposition_fraction", &o.min_decomposition_fraction);
  Read(node, "smoothing_attempts", &o.smoothing_attempts);
  Read(node, "smoothing_window", &o.smoothing_window);
  Read(node, "smoothing_time", &o.smoothing_time);
  Read(node, "tune_allocator", &o.tune_allocator);
  ReadMap(node, "metric", [&](const ConfigNode& n) { ReadMetric(n, &o.metric); });
  ReadMap(node, "validity", [&](const ConfigNode& n) { ReadValidity(n, &o.validity); });
  ReadMap(node, "local", [&](const ConfigNode& n) { ReadLocal(n, &o.local); });
  ReadMap(node, "projection", [&](const ConfigNode& n) { ReadProjection(n, &o.projection); });
  const std::string where = node.key_path().empty() ? node.file() : node.Where();
  try {
    o.Validate(where);
  } catch (const InputError& e) {
    // GsProjectionOptions::Validate() does not say where; prefix the file when missing.
    const std::string message = e.what();
    if (message.rfind(where, 0) == 0) throw;
    throw InputError(fmt::format("{}: projection: {}", where, message));
  }
  return o;
}

DmpPlannerOptions LoadDmpPlannerOptions(const std::filesystem::path& file,
                                        const DmpPlannerOptions& base) {
  return ReadDmpPlannerOptions(ConfigNode::LoadFile(file), base);
}

}  // namespace dexplan
