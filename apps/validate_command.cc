// SPDX-License-Identifier: BSD-3-Clause
// PLACEHOLDER: `dexplan validate` is to be written (issue 6, D2).
#include "apps/commands.h"

namespace dexplan::cli {

void AddValidateCommand(CLI::App*, std::ostream&, std::ostream&) {}

}  // namespace dexplan::cli
