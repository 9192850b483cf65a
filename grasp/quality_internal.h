// SPDX-License-Identifier: BSD-3-Clause
// The qhull run behind ComputeHull (grasp/quality.h), exposed for its tests.
#pragma once

#include "grasp/quality.h"

namespace dexplan::internal {

/// How far above a facet plane a point of an unmerged (`Q0`) hull may lie, in units of
/// qhull's roundoff bound for a distance (DISTround), for ComputeHull to keep that hull.
inline constexpr double kUnmergedHullRoundoffs = 10.0;

/// One qhull run on `n` 6-D points (`coordinates`, n rows of 6, not modified) with the
/// qhull flags `flag_text` (starting with "qhull"). kSuccess only if qhull succeeded and,
/// unless `max_excess_roundoffs` is infinite, every point lies at most that many DISTround
/// above every facet plane (so that each facet's offset is the hull's support value in its
/// normal's direction, not the artefact of a precision problem qhull did not report);
/// otherwise `message` says which. `options` is `flag_text` on success, empty otherwise.
HullSummary RunQhull(int n, double* coordinates, bool compute_volume, const char* flag_text,
                     double max_excess_roundoffs);

}  // namespace dexplan::internal
