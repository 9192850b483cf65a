// SPDX-License-Identifier: BSD-3-Clause
#include "planning/node_sampler.h"

#include <cmath>

#include "core/se3.h"

namespace dexplan {

Eigen::Matrix3d InformedRotation(const Eigen::Matrix3d& R_start, const Eigen::Matrix3d& R_goal,
                                 double slack, RandomGenerator* rng) {
  const double budget = RotationAngle(R_start.transpose() * R_goal) + slack;
  // Every rotation of the set lies within `budget` of R_start, so uniform draws from that
  // ball, kept when inside the set, are uniform on the set. A uniform rotation at angle a
  // from R_start has density proportional to 1 - cos(a): drawn here by rejection from a
  // uniform angle, about a random axis. (Uniform draws from all of SO(3) would hit the set
  // of a quarter turn with 0.5 rad of slack 2.6 % of the time; these hit it 7 % of the
  // time, and 13 % for no turn at all, where the whole group gives 0.1 %.)
  Eigen::Matrix3d R;
  for (int attempt = 0; attempt < kInformedRotationTries; ++attempt) {
    if (budget >= M_PI) {
      R = RandomRotation(rng);
    } else {
      double a = 0.0;
      do {
        a = rng->Uniform(0.0, budget);
      } while (rng->Uniform01() * (1.0 - std::cos(budget)) > 1.0 - std::cos(a));
      R = R_start * Eigen::AngleAxisd(a, rng->UnitVector()).matrix();
    }
    if (RotationAngle(R_start.transpose() * R) + RotationAngle(R.transpose() * R_goal) <=
        budget) {
      break;
    }
  }
  return R;
}

Eigen::Vector3d DrawFingertip(const HandModel& hand, int finger, const Eigen::Isometry3d& X_WO,
                              RandomGenerator* rng, FingerJointVector* q) {
  const FingerJointVector lower = hand.LowerLimits(finger);
  const FingerJointVector upper = hand.UpperLimits(finger);
  q->resize(lower.size());
  for (int k = 0; k < q->size(); ++k) (*q)[k] = rng->Uniform(lower[k], upper[k]);
  return X_WO.inverse() * FingertipPosition(hand, finger, *q);
}

GsNodeSampler::GsNodeSampler(const Problem& problem, const NodeSamplerOptions& options,
                             GsProjector* projector, ValidityChecker* checker)
    : problem_(problem), options_(options), projector_(projector), checker_(checker) {}

std::optional<SurfacePoint> GsNodeSampler::SampleContact(int f, const Eigen::Isometry3d& X_WO,
                                                         RandomGenerator* rng,
                                                         FingerJointVector* q_out) const {
  const HandModel& hand = problem_.hand;
  const ObjectModel& object = problem_.object;
  if (options_.contact_sampling == ContactSampling::kReachable) {
    FingerJointVector q;
    for (int attempt = 0; attempt < 200; ++attempt) {
      const Eigen::Vector3d p_OT = DrawFingertip(hand, f, X_WO, rng, &q);
      std::optional<SurfacePoint> point;
      if (object.is_star_shaped()) {
        point = object.RadialRayCast(p_OT - object.reference_point());
      } else {
        // The closest point lies on an edge or a vertex whenever the fingertip is in that
        // feature's Voronoi region; its face is then the query's choice, and another query
        // from the point itself (the validator's) may pick a face of another normal.
        point = DisambiguateContact(object, object.FindClosestPoint(p_OT).point);
      }
      if (!point || (p_OT - point->p_OS).dot(point->n_O) <= 0.0) continue;
      if (q_out != nullptr) *q_out = q;
      return point;
    }
    return std::nullopt;
  }
  const double min_cos = std::cos(options_.contact_cone_angle);
  const Eigen::Vector3d c_W = X_WO * object.reference_point();
  Eigen::Vector3d towards = (hand.X_WH() * hand.finger(f).X_HB).translation() - c_W;
  towards.z() = 0.0;
  if (towards.norm() < 1e-9) towards = Eigen::Vector3d::UnitX();
  towards.normalize();
  for (int attempt = 0; attempt < 200; ++attempt) {
    SurfacePoint point;
    if (object.is_star_shaped()) {
      const Eigen::Vector3d d_W = rng->UnitVector();
      if (d_W.dot(towards) < min_cos) continue;
      const auto hit = object.RadialRayCast(X_WO.linear().transpose() * d_W);
      if (!hit) continue;
      point = *hit;
    } else {
      point = object.SampleSurface(rng);
      const Eigen::Vector3d d_W = (X_WO * point.p_OS - c_W).normalized();
      if (d_W.dot(towards) < min_cos) continue;
    }
    // The surface must face the finger too, or its distal link cannot approach it from
    // outside (the validity check's approach test).
    if ((X_WO.linear() * point.n_O).dot(towards) < min_cos) continue;
    return point;
  }
  return std::nullopt;
}

Eigen::Isometry3d SampleGoalPose(const Problem& problem, RandomGenerator* rng) {
  const GoalRegion& region = problem.goal_region;
  Eigen::Isometry3d X = problem.X_WO_goal;
  if (region.exact()) return X;
  if (region.position_tolerance > 0.0) {
    // Uniform in the ball: a uniform direction, the radius by the cube root.
    X.translation() += region.position_tolerance * std::cbrt(rng->Uniform01()) * rng->UnitVector();
  }
  if (region.has_free_axis()) {
    X.linear() = X.linear() *
                 Eigen::AngleAxisd(rng->Uniform(-M_PI, M_PI), region.free_axis).matrix();
  }
  if (region.orientation_tolerance > 0.0) {
    // A uniform rotation within the tolerance: its angle has density proportional to
    // 1 - cos(a) (the Haar measure), drawn by rejection.
    const double t = std::min(region.orientation_tolerance, M_PI);
    double a = 0.0;
    do {
      a = rng->Uniform(0.0, t);
    } while (rng->Uniform01() * (1.0 - std::cos(t)) > 1.0 - std::cos(a));
    X.linear() = X.linear() * Eigen::AngleAxisd(a, rng->UnitVector()).matrix();
  }
  return X;
}

SurfacePoint InsetIntoFace(const ObjectModel& object, SurfacePoint point) {
  const Eigen::Vector3i& t = object.mesh().triangles[point.face];
  const Eigen::Vector3d v[3] = {object.mesh().vertices[t[0]], object.mesh().vertices[t[1]],
                                object.mesh().vertices[t[2]]};
  const Eigen::Vector3d centroid = (v[0] + v[1] + v[2]) / 3.0;
  // Distance (in the face's plane) from a point of the face to the line of edge i, the one
  // opposite vertex i.
  auto edge_distance = [&](const Eigen::Vector3d& p, int i) {
    const Eigen::Vector3d& a = v[(i + 1) % 3];
    const Eigen::Vector3d& b = v[(i + 2) % 3];
    const double length = (b - a).norm();
    return length > 0.0 ? (b - a).cross(p - a).norm() / length : 0.0;
  };
  // Distances are affine along p + s (centroid - p): the least s that puts the point
  // kFaceInset from every edge (or a third of the way to each edge from the centroid, on a
  // triangle too small for that).
  double s_min = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double d0 = edge_distance(point.p_OS, i);
    const double dc = edge_distance(centroid, i);
    const double target = std::min(kFaceInset, dc);
    if (d0 < target && dc > d0) s_min = std::max(s_min, (target - d0) / (dc - d0));
  }
  point.p_OS += std::min(1.0, s_min) * (centroid - point.p_OS);
  return point;
}

SurfacePoint DisambiguateContact(const ObjectModel& object, const SurfacePoint& point) {
  const SurfacePoint closest = object.FindClosestPoint(point.p_OS).point;
  if (closest.face == point.face || closest.n_O == point.n_O) return point;
  return InsetIntoFace(object, point);
}

bool ProjectFingerAtPose(ValidityChecker* checker, ManipulationConfiguration* config, int f,
                         IkEffort effort) {
  const HandModel& hand = checker->hand();
  for (int step = 0; step < kGoalProjectionSteps; ++step) {
    const ValidityReport r = checker->SolveFinger(config, f, effort);
    if (r.valid()) return true;
    if (r.failure != ValidityFailure::kIk) {
      return false;  // reached from inside the object: another contact will not help
    }
    // The closest surface point to the fingertip (for a round tip, to its centre: the
    // point it touches when lowered onto the surface).
    const Eigen::Vector3d p_OT = config->X_WO.inverse() * FingertipPosition(hand, f, config->q[f]);
    config->contacts[f] =
        InsetIntoFace(checker->object(), checker->object().FindClosestPoint(p_OT).point);
  }
  return false;
}

bool ProjectAtPose(ValidityChecker* checker, ManipulationConfiguration* config) {
  for (int f : config->GraspingFingers()) {
    if (!ProjectFingerAtPose(checker, config, f)) return false;
  }
  return true;
}

std::optional<ManipulationConfiguration> GsNodeSampler::SampleGoal(RandomGenerator* rng) {
  const HandModel& hand = problem_.hand;
  const Eigen::Isometry3d X_WO = SampleGoalPose(problem_, rng);
  ManipulationConfiguration node = MakeConfiguration(hand, X_WO, problem_.goal_grasp);
  if (problem_.goal_grasp.contacts.empty()) {
    if (options_.node_projection == NodeProjection::kFixedPose) {
      return SampleFixedPose(X_WO, rng);
    }
    for (int f = 0; f < hand.num_fingers(); ++f) {
      node.contacts[f] = SampleContact(f, X_WO, rng);
      if (!node.contacts[f]) return std::nullopt;
    }
    if (!ProjectAtPose(checker_, &node)) return std::nullopt;
  }
  if (!checker_->Check(&node).valid()) return std::nullopt;
  return node;
}

std::optional<ManipulationConfiguration> GsNodeSampler::Sample(RandomGenerator* rng) {
  const HandModel& hand = problem_.hand;
  GsSample sample;
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(options_.position_margin);
  const Eigen::Vector3d lo =
      problem_.X_WO_start.translation().cwiseMin(problem_.X_WO_goal.translation()) - margin;
  const Eigen::Vector3d hi =
      problem_.X_WO_start.translation().cwiseMax(problem_.X_WO_goal.translation()) + margin;
  sample.X_WO.linear() = rng->Uniform01() < options_.informed_fraction
                             ? InformedRotation(problem_.X_WO_start.linear(),
                                                problem_.X_WO_goal.linear(),
                                                options_.informed_slack, rng)
                             : RandomRotation(rng);
  for (int k = 0; k < 3; ++k) sample.X_WO.translation()[k] = rng->Uniform(lo[k], hi[k]);
  if (options_.node_projection == NodeProjection::kFixedPose) {
    return SampleFixedPose(sample.X_WO, rng);
  }
  for (int f = 0; f < hand.num_fingers(); ++f) {
    std::optional<SurfacePoint> point = SampleContact(f, sample.X_WO, rng);
    if (!point) return std::nullopt;
    Contact contact;
    contact.finger = f;
    contact.point = *point;
    sample.grasp.contacts.push_back(contact);
  }
  const GsProjectionResult projected = projector_->Project(sample);
  if (projected.status != SolverStatus::kSuccess) return std::nullopt;
  ManipulationConfiguration node = MakeConfiguration(hand, projected.X_WO, projected.grasp);
  for (std::size_t j = 0; j < projected.grasp.contacts.size(); ++j) {
    node.q[projected.grasp.contacts[j].finger] = projected.q[j];
  }
  if (!checker_->Check(&node).valid()) return std::nullopt;
  return node;
}

bool GsNodeSampler::DrawFingerAtPose(int f, ManipulationConfiguration* node,
                                     RandomGenerator* rng) {
  for (int draw = 0; draw < kFingerDraws; ++draw) {
    if (stop_ && stop_()) break;
    // The reachable sampler's joints put the fingertip next to its contact: IK starts there.
    FingerJointVector q;
    node->contacts[f] = SampleContact(f, node->X_WO, rng, &q);
    if (!node->contacts[f]) continue;
    if (options_.contact_sampling == ContactSampling::kReachable) node->q[f] = q;
    if (ProjectFingerAtPose(checker_, node, f, options_.ik_effort)) return true;
  }
  node->contacts[f].reset();
  return false;
}

std::optional<ManipulationConfiguration> GsNodeSampler::SampleFixedPose(
    const Eigen::Isometry3d& X_WO, RandomGenerator* rng) {
  const HandModel& hand = problem_.hand;
  ManipulationConfiguration node = MakeConfiguration(hand, X_WO, Grasp{});
  for (int f = 0; f < hand.num_fingers(); ++f) {
    if (!DrawFingerAtPose(f, &node, rng)) return std::nullopt;
  }
  // Every finger reaches its contact from outside; the checks of the whole grasp remain.
  // A failure names a finger to draw again: one of a colliding pair (either, at random, so
  // that neither finger is favoured), the finger whose links hit the object or the palm,
  // or any finger of a grasp that is not force closure.
  for (int repair = 0; repair <= kGraspRepairs; ++repair) {
    const ValidityReport report = checker_->Check(&node);
    if (report.valid()) return node;
    if (repair == kGraspRepairs) break;
    int f = -1;
    switch (report.failure) {
      case ValidityFailure::kCollision: {
        const bool a = report.a.type == BodyId::Type::kLink;
        const bool b = report.b.type == BodyId::Type::kLink;
        if (a && b) {
          f = rng->Uniform01() < 0.5 ? report.a.finger : report.b.finger;
        } else if (a || b) {
          f = a ? report.a.finger : report.b.finger;
        }
        break;
      }
      case ValidityFailure::kForceClosure:
        f = static_cast<int>(rng->Uniform01() * hand.num_fingers());
        f = std::min(f, hand.num_fingers() - 1);
        break;
      default:
        f = report.finger;
        break;
    }
    if (f < 0 || !DrawFingerAtPose(f, &node, rng)) return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace dexplan
