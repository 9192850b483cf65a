// SPDX-License-Identifier: BSD-3-Clause
#include "core/errors.h"

#include <cstdio>
#include <cstdlib>

namespace dexplan::internal {

void DemandFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "dexplan: internal error: %s:%d: condition failed: %s\n", file, line,
               condition);
  std::abort();
}

}  // namespace dexplan::internal
