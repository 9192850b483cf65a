// SPDX-License-Identifier: BSD-3-Clause
// Shared pieces of the Python module `dexplan` (docs/python.md): the wrapper types that tie a
// plan to its problem, numpy conversions, and the functions that bind each part.
#pragma once

#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "core/problem.h"
#include "planning/plan.h"

namespace dexplan::python {

namespace py = pybind11;

/// A plan and the problem it was made or read for: the problem's hand names the fingers of
/// the plan's JSON and sizes its joint arrays, so a Python Plan keeps its problem alive.
struct PyPlan {
  std::shared_ptr<const Problem> problem;
  Plan plan;
};

/// A 4 x 4 float64 array of a rigid transform (row-major, the last row 0 0 0 1).
py::array_t<double> PoseToArray(const Eigen::Isometry3d& X);
/// A float64 array of shape (n,) from a vector.
py::array_t<double> VectorToArray(const Eigen::Ref<const Eigen::VectorXd>& v);

/// A surface point as {"point", "normal" (outward, unit), "face"}, object frame.
py::dict ContactDict(const SurfacePoint& s);

/// The JSON text parsed by Python's json module (dicts, lists, floats, ints, None).
py::object JsonToPython(const std::string& json);

/// YAML flow text of a Python value (dict with str keys, list or tuple, bool, int, float,
/// str; numpy scalars too), for ConfigNode::LoadString and the readers of option files.
/// Floats are written in the shortest form that reads back to the same double; infinities
/// as `.inf`. @throws py::type_error for any other type (naming `where`).
std::string PythonToYaml(py::handle value, const std::string& where);

/// A YAML document (text) as Python values: maps to dicts, sequences to lists, scalars to
/// int, float (`.inf` too), bool or str in that order of trial.
py::object YamlToPython(const std::string& yaml);

/// The index of the finger `finger` names: an int in [0, num_fingers) or a finger name.
/// @throws py::index_error / py::value_error naming the fingers otherwise.
int FingerIndex(const HandModel& hand, py::handle finger);

void BindErrors(py::module_& m);
void BindProblem(py::module_& m);
void BindPlanning(py::module_& m);
void BindQuality(py::module_& m);

}  // namespace dexplan::python
