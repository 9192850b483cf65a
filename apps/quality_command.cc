// SPDX-License-Identifier: BSD-3-Clause
// PLACEHOLDER: `dexplan quality` is to be written (issue 3, B).
#include "apps/commands.h"

namespace dexplan::cli {

void AddQualityCommand(CLI::App*, std::ostream&, std::ostream&) {}

}  // namespace dexplan::cli
