// SPDX-License-Identifier: BSD-3-Clause
// GsProjectionOptions' table and Validate(), apart from the projection itself.
#include <string>

#include "core/option_table.h"
#include "solvers/gs_projection.h"

namespace dexplan {

const OptionTable<GsProjectionOptions>& GsProjectionOptionsTable() {
  using O = GsProjectionOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Number("translation_weight", &O::translation_weight, Positive())
          .Number("rotation_weight", &O::rotation_weight, Positive())
          .Number("contact_weight", &O::contact_weight, Positive())
          .Number("joint_weight", &O::joint_weight, NonNegative())
          .Number("radial_chart_radius", &O::radial_chart_radius, Positive())
          .Number("tangent_chart_radius", &O::tangent_chart_radius, Positive())
          .Choice("chart", &O::chart,
                  {{"auto", SurfaceChart::kAuto},
                   {"radial", SurfaceChart::kRadial},
                   {"tangent_plane", SurfaceChart::kTangentPlane}})
          .Number("tolerance", &O::tolerance, Positive())
          .Integer("max_iterations", &O::max_iterations, AtLeast(1))
          .Choice("method", &O::method,
                  {{"ipopt", ProjectionMethod::kIpopt}, {"newton", ProjectionMethod::kNewton}})
          .Integer("newton_max_iterations", &O::newton_max_iterations, AtLeast(1))
          .Flag("return_feasible_samples", &O::return_feasible_samples);
  return table;
}

void GsProjectionOptions::Validate(const std::string& where) const {
  GsProjectionOptionsTable().Validate(*this, where);
}

}  // namespace dexplan
