// SPDX-License-Identifier: BSD-3-Clause
#include "bench/problem_generator.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <libqhull_r/qhull_ra.h>

#include "core/errors.h"
#include "core/se3.h"
#include "planning/problem_checks.h"
#include "planning/validity.h"

namespace dexplan {
namespace {

constexpr double kPi = std::numbers::pi;

using Polygon = std::vector<Eigen::Vector2d>;

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Triangulates a simple counter-clockwise polygon by ear clipping; indices into `polygon`.
std::vector<Eigen::Vector3i> EarClip(const Polygon& polygon) {
  std::vector<int> left(polygon.size());
  for (std::size_t i = 0; i < left.size(); ++i) left[i] = static_cast<int>(i);
  std::vector<Eigen::Vector3i> triangles;
  while (left.size() > 3) {
    const int n = static_cast<int>(left.size());
    bool clipped = false;
    for (int i = 0; i < n && !clipped; ++i) {
      const int ia = left[(i + n - 1) % n];
      const int ib = left[i];
      const int ic = left[(i + 1) % n];
      const Eigen::Vector2d& a = polygon[ia];
      const Eigen::Vector2d& b = polygon[ib];
      const Eigen::Vector2d& c = polygon[ic];
      if (Cross2(b - a, c - b) <= 1e-12) continue;  // reflex or flat corner: not an ear
      bool empty = true;
      for (int j : left) {
        if (j == ia || j == ib || j == ic) continue;
        const Eigen::Vector2d& p = polygon[j];
        if (Cross2(b - a, p - a) >= 0 && Cross2(c - b, p - b) >= 0 && Cross2(a - c, p - c) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      triangles.emplace_back(ia, ib, ic);
      left.erase(left.begin() + i);
      clipped = true;
    }
    if (!clipped) throw std::runtime_error("EarClip: polygon is not simple");
  }
  triangles.emplace_back(left[0], left[1], left[2]);
  return triangles;
}

// A prism over a simple counter-clockwise polygon, from z = -height/2 to +height/2, with
// outward winding.
TriangleMesh Extrude(const Polygon& polygon, double height) {
  const int n = static_cast<int>(polygon.size());
  TriangleMesh mesh;
  for (const Eigen::Vector2d& p : polygon) mesh.vertices.emplace_back(p.x(), p.y(), -height / 2);
  for (const Eigen::Vector2d& p : polygon) mesh.vertices.emplace_back(p.x(), p.y(), height / 2);
  for (const Eigen::Vector3i& t : EarClip(polygon)) {
    mesh.triangles.emplace_back(t[0] + n, t[1] + n, t[2] + n);  // top, counter-clockwise
    mesh.triangles.emplace_back(t[0], t[2], t[1]);              // bottom, reversed
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(i, j, j + n);
    mesh.triangles.emplace_back(i, j + n, i + n);
  }
  return mesh;
}

// The triangulated convex hull of `points` (3-D), wound outward; nullopt if qhull fails.
std::optional<TriangleMesh> ConvexHull(const std::vector<Eigen::Vector3d>& points) {
  std::vector<coordT> coordinates;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
    centroid += p;
  }
  centroid /= static_cast<double>(points.size());
  // qhull's messages are dropped: a failed hull is simply drawn again.
  const std::unique_ptr<FILE, int (*)(FILE*)> errors(std::fopen("/dev/null", "w"), &std::fclose);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors.get());
  char flags[] = "qhull Qt";
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(),
                                     False, flags, nullptr, errors.get());
  std::optional<TriangleMesh> mesh;
  if (exit_code == 0) {
    mesh.emplace();
    std::map<int, int> index;  // qhull point id -> mesh vertex
    facetT* facet;
    FORALLfacets {
      std::vector<int> corners;
      vertexT* vertex;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        const int id = qh_pointid(qh, vertex->point);
        const auto [it, inserted] = index.emplace(id, static_cast<int>(mesh->vertices.size()));
        if (inserted) mesh->vertices.push_back(points[id]);
        corners.push_back(it->second);
      }
      if (corners.size() != 3) continue;
      Eigen::Vector3i t(corners[0], corners[1], corners[2]);
      const Eigen::Vector3d& a = mesh->vertices[t[0]];
      const Eigen::Vector3d& b = mesh->vertices[t[1]];
      const Eigen::Vector3d& c = mesh->vertices[t[2]];
      if ((b - a).cross(c - a).dot(a - centroid) < 0) std::swap(t[1], t[2]);
      mesh->triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int current_long = 0;
  int total_long = 0;
  qh_memfreeshort(qh, &current_long, &total_long);
  return mesh;
}

// An L, T or U outline (two or three rectangles), counter-clockwise, unit scale.
Polygon BoxUnionOutline(RandomGenerator* rng) {
  const double a = rng->Uniform(0.6, 1.0);   // half-width of the base bar
  const double b = rng->Uniform(0.25, 0.5);  // thickness of the base bar
  const double d = rng->Uniform(0.7, 1.2);   // total height of the outline
  const double w = rng->Uniform(0.2, 0.45);  // width of an upright bar
  switch (rng->UniformIndex(3)) {
    case 0:  // L
      return {{-a, 0}, {a, 0}, {a, b}, {-a + 2 * w, b}, {-a + 2 * w, d}, {-a, d}};
    case 1:  // T
      return {{-a, 0}, {a, 0}, {a, b}, {w, b}, {w, d}, {-w, d}, {-w, b}, {-a, b}};
    default:  // U
      return {{-a, 0}, {a, 0}, {a, d}, {a - w, d}, {a - w, b}, {-a + w, b}, {-a + w, d}, {-a, d}};
  }
}

// A star-shaped polygon about the origin: sorted random angles, random radii.
Polygon RandomPolygon(RandomGenerator* rng) {
  const int n = 4 + static_cast<int>(rng->UniformIndex(9));  // 12 triangles at least
  std::vector<double> angles;
  for (int i = 0; i < n; ++i) angles.push_back(2 * kPi * (i + rng->Uniform(0.1, 0.9)) / n);
  Polygon polygon;
  for (double angle : angles) {
    const double r = rng->Uniform(0.35, 1.0);
    polygon.emplace_back(r * std::cos(angle), r * std::sin(angle));
  }
  return polygon;
}

TriangleMesh MakeBaseShape(ObjectClass object_class, int target_triangles, RandomGenerator* rng) {
  switch (object_class) {
    case ObjectClass::kHull: {
      const Eigen::Vector3d axes(rng->Uniform(0.4, 1.0), rng->Uniform(0.4, 1.0),
                                 rng->Uniform(0.4, 1.0));
      const int n = std::clamp(target_triangles / 2 + 2, 8, 60);
      for (;;) {
        std::vector<Eigen::Vector3d> points;
        for (int i = 0; i < n; ++i) points.push_back(rng->InBall(1.0).cwiseProduct(axes));
        if (auto hull = ConvexHull(points); hull && hull->triangles.size() >= 12) return *hull;
      }
    }
    case ObjectClass::kExtrusion:
      return Extrude(RandomPolygon(rng), rng->Uniform(0.4, 1.6));
    case ObjectClass::kBoxUnion:
      return Extrude(BoxUnionOutline(rng), rng->Uniform(0.3, 0.9));
    case ObjectClass::kTorus: {
      const double minor = rng->Uniform(0.25, 0.6);
      // n_major * n_minor * 2 triangles, with the grid's cells about square.
      const double cells = std::max(9.0, target_triangles / 2.0);
      const int n_minor = std::max(3, static_cast<int>(std::round(std::sqrt(cells * minor))));
      const int n_major = std::max(3, static_cast<int>(std::round(cells / n_minor)));
      return MakeTorus(1.0, minor, n_major, n_minor);
    }
  }
  throw std::logic_error("MakeBaseShape: unknown class");
}

void DemandOptions(const ProblemGeneratorOptions& options) {
  if (options.max_attempts <= 0) {
    throw InputError(fmt::format("generate: attempts must be positive, got {}",
                                 options.max_attempts));
  }
  if (!(options.max_offset >= 0) || !std::isfinite(options.max_offset)) {
    throw InputError(fmt::format("generate: max_offset must be >= 0 (m), got {}",
                                 options.max_offset));
  }
  if (options.mesh) {
    if (options.mesh->triangles.empty()) throw InputError("generate: the mesh has no triangles");
    const bool safe = !options.name.empty() &&
                      std::all_of(options.name.begin(), options.name.end(), [](char c) {
                        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
                               c == '-' || c == '.';
                      });
    if (!safe || options.name.front() == '.') {
      throw InputError(fmt::format(
          "generate: name '{}': expected letters, digits, '_', '-' or '.' (a file name "
          "stem)",
          options.name));
    }
  }
  if (options.start_rotation) {
    const Eigen::Matrix3d& R = *options.start_rotation;
    if (!R.allFinite() || !(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
        !(R.determinant() > 0)) {
      throw InputError("generate: the start orientation is not a rotation");
    }
  }
  if (options.turn) {
    const Eigen::Vector3d& axis = options.turn->axis();
    if (!axis.allFinite() || !(axis.norm() > 0) || !std::isfinite(options.turn->angle())) {
      throw InputError(
          "generate: the goal turn needs a finite, non-zero axis and a finite angle");
    }
  }
}

// One random surface contact per finger for the object at X_WO, each within the cone
// towards its finger's base and on surface facing it; nullopt if a finger found none.
std::optional<ManipulationConfiguration> RandomGrasp(const HandModel& hand,
                                                     const ObjectModel& object,
                                                     const Eigen::Isometry3d& X_WO,
                                                     double cone_angle, RandomGenerator* rng) {
  ManipulationConfiguration config = MakeConfiguration(hand, X_WO, Grasp{});
  const double min_cos = std::cos(cone_angle);
  const Eigen::Vector3d c_W = X_WO * object.reference_point();
  for (int f = 0; f < hand.num_fingers(); ++f) {
    Eigen::Vector3d towards = (hand.X_WH() * hand.finger(f).X_HB).translation() - c_W;
    towards.z() = 0.0;
    if (towards.norm() < 1e-9) towards = Eigen::Vector3d::UnitX();
    towards.normalize();
    bool found = false;
    for (int attempt = 0; attempt < 200 && !found; ++attempt) {
      const SurfacePoint point = object.SampleSurface(rng);
      const Eigen::Vector3d d_W = (X_WO * point.p_OS - c_W).normalized();
      if (d_W.dot(towards) < min_cos) continue;
      if ((X_WO.linear() * point.n_O).dot(towards) < min_cos) continue;
      config.contacts[f] = point;
      found = true;
    }
    if (!found) return std::nullopt;
  }
  return config;
}

std::string Number(double value) { return fmt::format("{:.17g}", value); }

std::string PoseYaml(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d& p = X.translation();
  return fmt::format("{{xyz: [{}, {}, {}], quat: [{}, {}, {}, {}]}}", Number(p.x()),
                     Number(p.y()), Number(p.z()), Number(q.w()), Number(q.x()), Number(q.y()),
                     Number(q.z()));
}

std::string GraspYaml(const HandModel& hand, const ManipulationConfiguration& config) {
  std::string out;
  for (int f = 0; f < config.num_fingers(); ++f) {
    if (!config.grasping(f)) continue;
    const Eigen::Vector3d& p = config.contacts[f]->p_OS;
    out += fmt::format("    {}: [{}, {}, {}]\n", hand.finger(f).name, Number(p.x()),
                       Number(p.y()), Number(p.z()));
  }
  return out;
}

}  // namespace

std::string_view ToString(ObjectClass object_class) {
  switch (object_class) {
    case ObjectClass::kHull:
      return "hull";
    case ObjectClass::kExtrusion:
      return "extrusion";
    case ObjectClass::kBoxUnion:
      return "boxes";
    case ObjectClass::kTorus:
      return "torus";
  }
  return "unknown";
}

std::optional<ObjectClass> ParseObjectClass(std::string_view name) {
  for (ObjectClass c : {ObjectClass::kHull, ObjectClass::kExtrusion, ObjectClass::kBoxUnion,
                        ObjectClass::kTorus}) {
    if (ToString(c) == name) return c;
  }
  return std::nullopt;
}

TriangleMesh SubdivideMidpoints(const TriangleMesh& mesh) {
  TriangleMesh out;
  out.vertices = mesh.vertices;
  std::map<std::pair<int, int>, int> midpoints;
  auto midpoint = [&](int i, int j) {
    const std::pair<int, int> key(std::min(i, j), std::max(i, j));
    const auto [it, inserted] = midpoints.emplace(key, static_cast<int>(out.vertices.size()));
    if (inserted) out.vertices.push_back(0.5 * (mesh.vertices[i] + mesh.vertices[j]));
    return it->second;
  };
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int ab = midpoint(t[0], t[1]);
    const int bc = midpoint(t[1], t[2]);
    const int ca = midpoint(t[2], t[0]);
    out.triangles.emplace_back(t[0], ab, ca);
    out.triangles.emplace_back(ab, t[1], bc);
    out.triangles.emplace_back(ca, bc, t[2]);
    out.triangles.emplace_back(ab, bc, ca);
  }
  return out;
}

TriangleMesh MakeRandomObject(ObjectClass object_class, RandomGenerator* rng) {
  const double size = rng->Uniform(0.03, 0.12);
  const int target = static_cast<int>(std::exp(rng->Uniform(std::log(12.0), std::log(10000.0))));
  TriangleMesh mesh = MakeBaseShape(object_class, target, rng);
  while (mesh.triangles.size() * 4 <= static_cast<std::size_t>(target)) {
    mesh = SubdivideMidpoints(mesh);
  }
  Eigen::Vector3d lo = mesh.vertices.front();
  Eigen::Vector3d hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double scale = size / (hi - lo).maxCoeff();
  for (Eigen::Vector3d& v : mesh.vertices) v = (v - centre) * scale;
  return mesh;
}

GeneratedProblem GenerateProblem(const HandModel& hand, const ProblemGeneratorOptions& options) {
  DemandOptions(options);
  RandomGenerator rng(DeriveSeed(options.seed, static_cast<std::uint64_t>(options.object_class)));
  GeneratedProblem problem;
  problem.object_class = options.object_class;
  problem.seed = options.seed;
  problem.given_mesh = options.mesh.has_value();
  problem.name = problem.given_mesh
                     ? options.name
                     : fmt::format("soak_{}_{}", ToString(options.object_class), options.seed);
  problem.mesh = problem.given_mesh ? *options.mesh : MakeRandomObject(options.object_class, &rng);
  const std::string object_name =
      problem.given_mesh ? options.name : std::string(ToString(options.object_class));
  const ObjectModel object(object_name, problem.mesh, problem.name);
  ValidityChecker checker(hand, object);
  // Valid, and some finger can let go: without one, no one-finger regrasp can leave the
  // start or reach the goal, and the planner rejects the problem up front.
  const auto acceptable = [&](ManipulationConfiguration* config) {
    return checker.Check(config).valid() &&
           CheckReleasable(object, *config, checker.options()).any();
  };
  const auto fail = [&](const char* which, int attempts) {
    return std::runtime_error(fmt::format(
        "generate: no valid {} grasp found for {} {} seed {} ({} triangles, {:.3f} m) in "
        "{} attempts",
        which, problem.given_mesh ? "mesh" : "class", object_name, options.seed,
        object.num_triangles(),
        (object.bbox_max() - object.bbox_min()).maxCoeff(), attempts));
  };

  // Start: a new pose and new contacts per candidate.
  bool found = false;
  for (int attempt = 1; attempt <= options.max_attempts && !found; ++attempt) {
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.linear() = options.start_rotation ? *options.start_rotation : RandomRotation(&rng);
    const Eigen::Vector3d offset(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    // The reference point (where torques are taken) goes to the nominal position.
    X_WO.translation() = options.nominal_position + options.max_offset * offset -
                         X_WO.linear() * object.reference_point();
    auto config = RandomGrasp(hand, object, X_WO, options.contact_cone_angle, &rng);
    problem.start_attempts = attempt;
    if (config && acceptable(&*config)) {
      problem.start = *config;
      found = true;
    }
  }
  if (!found) throw fail("start", options.max_attempts);

  // Goal: a turn about the reference point; a new turn every 20 candidates.
  found = false;
  Eigen::Isometry3d X_WO_goal = Eigen::Isometry3d::Identity();
  for (int attempt = 1; attempt <= options.max_attempts && !found; ++attempt) {
    if (attempt == 1 || (attempt % 20 == 1 && !options.turn)) {
      if (options.turn) {
        problem.turn_angle = options.turn->angle();
        problem.turn_axis = options.turn->axis().normalized();
      } else {
        problem.turn_angle = rng.Uniform(kPi / 6, kPi);
        problem.turn_axis =
            rng.Uniform01() < 0.5 ? Eigen::Vector3d::UnitZ() : rng.UnitVector();
      }
      const Eigen::Matrix3d R(Eigen::AngleAxisd(problem.turn_angle, problem.turn_axis));
      const Eigen::Vector3d c_W = problem.start.X_WO * object.reference_point();
      X_WO_goal.linear() = R * problem.start.X_WO.linear();
      X_WO_goal.translation() = c_W - X_WO_goal.linear() * object.reference_point();
    }
    auto config = RandomGrasp(hand, object, X_WO_goal, options.contact_cone_angle, &rng);
    problem.goal_attempts = attempt;
    if (config && acceptable(&*config)) {
      problem.goal = *config;
      found = true;
    }
  }
  if (!found) throw fail("goal", options.max_attempts);
  return problem;
}

std::filesystem::path WriteGeneratedProblem(const GeneratedProblem& problem,
                                            const HandModel& hand,
                                            const std::filesystem::path& hand_file,
                                            const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  const std::filesystem::path mesh_path = dir / (problem.name + ".off");
  const std::filesystem::path yaml_path = dir / (problem.name + ".yaml");
  {
    std::ofstream off(mesh_path);
    off << "OFF\n"
        << problem.mesh.vertices.size() << " " << problem.mesh.triangles.size() << " 0\n";
    for (const Eigen::Vector3d& v : problem.mesh.vertices) {
      off << Number(v.x()) << " " << Number(v.y()) << " " << Number(v.z()) << "\n";
    }
    for (const Eigen::Vector3i& t : problem.mesh.triangles) {
      off << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    }
    if (!off) throw InputError(fmt::format("generate: cannot write '{}'", mesh_path.string()));
  }
  const std::filesystem::path hand_ref = std::filesystem::relative(
      std::filesystem::absolute(hand_file), std::filesystem::absolute(dir));
  std::ofstream yaml(yaml_path);
  const std::string origin =
      problem.given_mesh ? fmt::format("--mesh ... --name {}", problem.name)
                         : fmt::format("--class {}", ToString(problem.object_class));
  yaml << fmt::format(
      "# Generated by `dexplan generate {} --seed {}`: {} triangles, goal turned by\n"
      "# {:.1f} deg about [{:.4f}, {:.4f}, {:.4f}]; start and goal pass the validity checks,\n"
      "# and in each some finger can let go.\n",
      origin, problem.seed, problem.mesh.triangles.size(),
      problem.turn_angle * 180 / kPi, problem.turn_axis.x(), problem.turn_axis.y(),
      problem.turn_axis.z());
  yaml << "name: " << problem.name << "\n";
  yaml << "hand: " << hand_ref.string() << "\n";
  yaml << "object: {name: "
       << (problem.given_mesh ? std::string_view(problem.name) : ToString(problem.object_class))
       << ", shape: mesh, file: " << mesh_path.filename().string() << "}\n";
  yaml << "start:\n  object_pose: " << PoseYaml(problem.start.X_WO) << "\n  grasp:\n"
       << GraspYaml(hand, problem.start);
  yaml << "goal:\n  object_pose: " << PoseYaml(problem.goal.X_WO) << "\n  grasp:\n"
       << GraspYaml(hand, problem.goal);
  if (!yaml) throw InputError(fmt::format("generate: cannot write '{}'", yaml_path.string()));
  return yaml_path;
}

}  // namespace dexplan
