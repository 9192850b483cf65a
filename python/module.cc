// SPDX-License-Identifier: BSD-3-Clause
// The compiled part of the Python package `dexplan` (python/dexplan/__init__.py re-exports it).
#include "core/version.h"
#include "python/bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "dexplan: dexterous manipulation planning with probabilistic roadmaps in continuous "
      "grasp subspaces (docs/python.md).";
  m.attr("__version__") = dexplan::kVersion;
  dexplan::python::BindErrors(m);
  dexplan::python::BindProblem(m);
  dexplan::python::BindPlanning(m);
  dexplan::python::BindQuality(m);
}
