// SPDX-License-Identifier: BSD-3-Clause
// Python bindings of the models: load_problem, Problem, Hand, Finger, Object.
#include <cmath>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/hand_model.h"
#include "core/object_model.h"
#include "core/problem.h"
#include "python/bindings.h"

namespace dexplan::python {
namespace {

// The problem a Hand or Object view belongs to (kept alive by the view).
struct HandView {
  std::shared_ptr<const Problem> problem;
  const HandModel& hand() const { return problem->hand; }
};
struct ObjectView {
  std::shared_ptr<const Problem> problem;
  const ObjectModel& object() const { return problem->object; }
};

// {finger name: {"point", "normal", "face"}} of a grasp (object frame).
py::dict GraspDict(const HandModel& hand, const Grasp& grasp) {
  py::dict d;
  for (const Contact& c : grasp.contacts) d[py::str(hand.finger(c.finger).name)] = ContactDict(c.point);
  return d;
}

// A (n,) or (B, n) float64 array of joint angles for finger `finger`.
py::array_t<double, py::array::c_style | py::array::forcecast> JointArray(const HandModel& hand,
                                                                         int finger,
                                                                         py::handle q) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(q);
  if (!a) throw py::type_error("q: expected an array of joint angles (rad)");
  const int n = hand.num_joints(finger);
  if ((a.ndim() != 1 && a.ndim() != 2) || a.shape(a.ndim() - 1) != n) {
    std::string shape;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(fmt::format(
        "q: expected shape ({0},) or (B, {0}) for finger {1} ({0} joints), got ({2})", n,
        hand.finger(finger).name, shape));
  }
  const double* data = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(data[i])) throw py::value_error("q: expected finite joint angles");
  }
  return a;
}

// Forward kinematics of one finger: link frames and fingertip, for one q or a batch.
py::dict ForwardKinematics(const HandModel& hand, py::handle finger_arg, py::handle q_arg) {
  const int finger = FingerIndex(hand, finger_arg);
  const auto q = JointArray(hand, finger, q_arg);
  const int n = hand.num_joints(finger);
  const bool batch = q.ndim() == 2;
  const py::ssize_t B = batch ? q.shape(0) : 1;
  std::vector<py::ssize_t> link_shape = {n, 4, 4};
  std::vector<py::ssize_t> tip_shape = {3};
  if (batch) {
    link_shape.insert(link_shape.begin(), B);
    tip_shape.insert(tip_shape.begin(), B);
  }
  py::array_t<double> links(link_shape);
  py::array_t<double> tips(tip_shape);
  double* L = links.mutable_data();
  double* T = tips.mutable_data();
  FingerData data;
  for (py::ssize_t b = 0; b < B; ++b) {
    const Eigen::Map<const Eigen::VectorXd> qb(q.data() + b * n, n);
    UpdateFingerKinematics(hand, finger, qb, &data);
    for (int j = 0; j < n; ++j) {
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) L[((b * n + j) * 4 + r) * 4 + c] = data.X_WL[j].matrix()(r, c);
      }
    }
    for (int k = 0; k < 3; ++k) T[b * 3 + k] = data.p_WT(k);
  }
  py::dict out;
  out["links"] = links;
  out["fingertip"] = tips;
  return out;
}

py::dict RegionDict(const GoalRegion& region) {
  py::dict d;
  d["position_tolerance"] = region.position_tolerance;
  d["orientation_tolerance"] = region.orientation_tolerance;
  d["free_axis"] = region.has_free_axis() ? py::object(VectorToArray(region.free_axis))
                                          : py::object(py::none());
  return d;
}

}  // namespace

void BindProblem(py::module_& m) {
  py::class_<Problem, std::shared_ptr<Problem>> problem(
      m, "Problem",
      "A manipulation query read from a problem YAML file (docs/problem-format.md): hand, "
      "object, start and goal.");
  py::class_<HandView> hand(m, "Hand", "The problem's hand: a motionless palm and finger chains.");
  py::class_<ObjectView> object(m, "Object", "The problem's object: a triangle mesh (m).");

  m.def(
      "load_problem",
      [](const std::filesystem::path& path) {
        std::shared_ptr<Problem> p;
        {
          py::gil_scoped_release release;
          p = std::make_shared<Problem>(LoadProblem(path));
        }
        return p;
      },
      py::arg("path"),
      "Loads a problem YAML file (docs/problem-format.md). Raises InputError (a ValueError) "
      "naming the file, line and key of the first problem.");

  problem.def_property_readonly("name", [](const Problem& p) { return p.name; })
      .def_property_readonly("source", [](const Problem& p) { return p.source.string(); },
                             "The YAML file it came from.")
      .def_property_readonly("hand",
                             [](const std::shared_ptr<Problem>& p) { return HandView{p}; })
      .def_property_readonly("object",
                             [](const std::shared_ptr<Problem>& p) { return ObjectView{p}; })
      .def_property_readonly("start_pose", [](const Problem& p) { return PoseToArray(p.X_WO_start); },
                             "The object's start pose X_WO (4 x 4, world frame).")
      .def_property_readonly("goal_pose", [](const Problem& p) { return PoseToArray(p.X_WO_goal); },
                             "The object's goal pose X_WO (4 x 4); see goal_region.")
      .def_property_readonly(
          "start_grasp", [](const Problem& p) { return GraspDict(p.hand, p.start_grasp); },
          "The start's contacts: {finger name: {'point', 'normal' (outward), 'face'}}, object "
          "frame.")
      .def_property_readonly(
          "goal_grasp",
          [](const Problem& p) -> py::object {
            if (p.goal_grasp.contacts.empty()) return py::none();
            return GraspDict(p.hand, p.goal_grasp);
          },
          "The goal's contacts as start_grasp, or None when any grasp at the goal is a goal.")
      .def_property_readonly(
          "goal_region",
          [](const Problem& p) -> py::object {
            if (p.goal_region.exact()) return py::none();
            return RegionDict(p.goal_region);
          },
          "The goal poses around goal_pose: {'position_tolerance' (m), "
          "'orientation_tolerance' (rad), 'free_axis' (object frame, or None)}; None when the "
          "goal is the pose alone.")
      .def_property_readonly(
          "start_q",
          [](const Problem& p) {
            py::dict d;
            for (std::size_t f = 0; f < p.start_q.size(); ++f) {
              if (p.start_q[f]) d[py::str(p.hand.finger(static_cast<int>(f)).name)] =
                  VectorToArray(*p.start_q[f]);
            }
            return d;
          },
          "The start's joint angles (rad) per finger, when the problem gave them (start.q).")
      .def_property_readonly("contact_tolerance", [](const Problem& p) { return p.contact_tolerance; })
      .def("__repr__", [](const Problem& p) {
        return fmt::format("<dexplan.Problem '{}': hand {} ({} fingers), object {} ({} triangles)>",
                           p.name, p.hand.name(), p.hand.num_fingers(), p.object.name(),
                           p.object.num_triangles());
      });

  hand.def_property_readonly("name", [](const HandView& h) { return h.hand().name(); })
      .def_property_readonly("num_fingers", [](const HandView& h) { return h.hand().num_fingers(); })
      .def_property_readonly("finger_names",
                             [](const HandView& h) {
                               std::vector<std::string> names;
                               for (const FingerModel& f : h.hand().fingers()) names.push_back(f.name);
                               return names;
                             })
      .def_property_readonly("palm_pose", [](const HandView& h) { return PoseToArray(h.hand().X_WH()); },
                             "The palm frame H in the world (4 x 4).")
      .def(
          "num_joints",
          [](const HandView& h, py::handle finger) {
            return h.hand().num_joints(FingerIndex(h.hand(), finger));
          },
          py::arg("finger"), "Joints of a finger (index or name).")
      .def(
          "joint_names",
          [](const HandView& h, py::handle finger) {
            std::vector<std::string> names;
            const FingerModel& f = h.hand().finger(FingerIndex(h.hand(), finger));
            for (int k : f.coordinate_joints) names.push_back(f.joints[k].name);
            return names;
          },
          py::arg("finger"), "Names of a finger's joint-vector coordinates (coupled joints "
          "follow them and are not listed).")
      .def(
          "lower_limits",
          [](const HandView& h, py::handle finger) {
            return VectorToArray(h.hand().LowerLimits(FingerIndex(h.hand(), finger)));
          },
          py::arg("finger"), "Lower joint limits (rad).")
      .def(
          "upper_limits",
          [](const HandView& h, py::handle finger) {
            return VectorToArray(h.hand().UpperLimits(FingerIndex(h.hand(), finger)));
          },
          py::arg("finger"), "Upper joint limits (rad).")
      .def(
          "forward_kinematics",
          [](const HandView& h, py::handle finger, py::handle q) {
            return ForwardKinematics(h.hand(), finger, q);
          },
          py::arg("finger"), py::arg("q"),
          "Forward kinematics of a finger (index or name) at joint angles q (rad), shape (n,) "
          "or (B, n): {'links': the child link frame of each joint in the world, (n, 4, 4) or "
          "(B, n, 4, 4); 'fingertip': (3,) or (B, 3)}.")
      .def("__repr__", [](const HandView& h) {
        return fmt::format("<dexplan.Hand '{}': {} fingers, {} joints>", h.hand().name(),
                           h.hand().num_fingers(), h.hand().total_joints());
      });

  object.def_property_readonly("name", [](const ObjectView& o) { return o.object().name(); })
      .def_property_readonly("num_triangles", [](const ObjectView& o) { return o.object().num_triangles(); })
      .def_property_readonly(
          "vertices",
          [](const ObjectView& o) {
            const auto& v = o.object().mesh().vertices;
            py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
            auto r = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < v.size(); ++i) {
              for (int k = 0; k < 3; ++k) r(static_cast<py::ssize_t>(i), k) = v[i](k);
            }
            return a;
          },
          "Vertices (V x 3, m, object frame).")
      .def_property_readonly(
          "triangles",
          [](const ObjectView& o) {
            const auto& t = o.object().mesh().triangles;
            py::array_t<int> a({static_cast<py::ssize_t>(t.size()), py::ssize_t{3}});
            auto r = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < t.size(); ++i) {
              for (int k = 0; k < 3; ++k) r(static_cast<py::ssize_t>(i), k) = t[i](k);
            }
            return a;
          },
          "Triangles (T x 3 vertex indices, counter-clockwise seen from outside).")
      .def_property_readonly("volume", [](const ObjectView& o) { return o.object().volume(); })
      .def_property_readonly("surface_area", [](const ObjectView& o) { return o.object().surface_area(); })
      .def_property_readonly("rho", [](const ObjectView& o) { return o.object().rho(); },
                             "The torque scale of its grasps' wrenches (m).")
      .def_property_readonly("reference_point",
                             [](const ObjectView& o) { return VectorToArray(o.object().reference_point()); })
      .def_property_readonly("is_star_shaped", [](const ObjectView& o) { return o.object().is_star_shaped(); })
      .def(
          "closest_point",
          [](const ObjectView& o, const Eigen::Vector3d& p) {
            if (!p.allFinite()) throw py::value_error("p: expected a finite point");
            const ClosestPoint c = o.object().FindClosestPoint(p);
            py::dict d = ContactDict(c.point);
            d["distance"] = c.distance;
            return d;
          },
          py::arg("p"),
          "The closest surface point to p (object frame): {'point', 'normal' (outward), "
          "'face', 'distance'}.")
      .def("__repr__", [](const ObjectView& o) {
        return fmt::format("<dexplan.Object '{}': {} triangles>", o.object().name(),
                           o.object().num_triangles());
      });
}

}  // namespace dexplan::python
