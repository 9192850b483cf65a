// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string>
#include <string_view>

namespace dexplan::internal {

/// The text of a web file embedded into the library at build time (viewer/embed_web.cmake):
/// `three.core.js`, `three.module.js`, `OrbitControls.js` (three.js, pinned in
/// third_party/web/package.json), `viewer.html`, `viewer.css`, `viewer.js` (viewer/web/).
/// Empty for an unknown name.
std::string EmbeddedWebFile(std::string_view name);

}  // namespace dexplan::internal
