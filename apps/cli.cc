// SPDX-License-Identifier: BSD-3-Clause
#include "apps/cli.h"

namespace dexplan::cli {

int Run(const std::vector<std::string>&, std::ostream&, std::ostream&) { return kExitFailure; }

}  // namespace dexplan::cli
