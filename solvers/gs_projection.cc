// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/gs_projection.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <string>

#include <Eigen/Cholesky>
#include <coin/IpSolveStatistics.hpp>
#include <fmt/format.h>

#include "core/errors.h"
#include "solvers/ipopt_nlp_internal.h"

namespace dexplan {
namespace {

constexpr int kPoseVariables = 7;  // p_WO (3) + quaternion (4)
constexpr int kChartVariables = 2;

// Unit vectors t1, t2 completing n (unit) to a right-handed orthonormal frame.
void TangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2) {
  const Eigen::Vector3d helper =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *t1 = n.cross(helper).normalized();
  *t2 = n.cross(*t1);
}

// R(quat) v with the homogeneous quadratic form R = (w² − |r|²) I + 2 r rᵀ + 2 w [r]×, equal
// to the rotation matrix of quat at |quat| = 1 (quat = (w, r)).
Eigen::Vector3d RotateQuadratic(const Eigen::Vector4d& quat, const Eigen::Vector3d& v) {
  const double w = quat[0];
  const Eigen::Vector3d r = quat.tail<3>();
  return (w * w - r.squaredNorm()) * v + 2.0 * r.dot(v) * r + 2.0 * w * r.cross(v);
}

Eigen::Matrix3d RotationQuadratic(const Eigen::Vector4d& quat) {
  Eigen::Matrix3d R;
  for (int k = 0; k < 3; ++k) R.col(k) = RotateQuadratic(quat, Eigen::Vector3d::Unit(k));
  return R;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// ∂(R(quat) v)/∂quat, 3 x 4.
Eigen::Matrix<double, 3, 4> RotateQuadraticJacobian(const Eigen::Vector4d& quat,
                                                    const Eigen::Vector3d& v) {
  const double w = quat[0];
  const Eigen::Vector3d r = quat.tail<3>();
  Eigen::Matrix<double, 3, 4> D;
  D.col(0) = 2.0 * w * v + 2.0 * r.cross(v);
  D.rightCols<3>() = -2.0 * v * r.transpose() + 2.0 * r * v.transpose() +
                     2.0 * r.dot(v) * Eigen::Matrix3d::Identity() - 2.0 * w * Skew(v);
  return D;
}

// ∂²(μ · R(quat) v)/∂quat², 4 x 4 (constant in quat).
Eigen::Matrix4d RotateQuadraticHessian(const Eigen::Vector3d& v, const Eigen::Vector3d& mu) {
  Eigen::Matrix4d H;
  H(0, 0) = 2.0 * mu.dot(v);
  const Eigen::Vector3d cross = 2.0 * v.cross(mu);
  H.block<1, 3>(0, 1) = cross.transpose();
  H.block<3, 1>(1, 0) = cross;
  H.block<3, 3>(1, 1) = -2.0 * mu.dot(v) * Eigen::Matrix3d::Identity() +
                        2.0 * (v * mu.transpose() + mu * v.transpose());
  return H;
}

}  // namespace

GsProjectionNlp::GsProjectionNlp(const HandModel& hand, const ObjectModel& object,
                                 const GsSample& sample, const GsProjectionOptions& options)
    : hand_(&hand), object_(&object), options_(options) {
  options_.Validate();
  chart_ = options_.chart;
  if (chart_ == SurfaceChart::kAuto) {
    chart_ = object.is_star_shaped() ? SurfaceChart::kRadial : SurfaceChart::kTangentPlane;
  }
  if (chart_ == SurfaceChart::kRadial && !object.is_star_shaped()) {
    throw InputError(fmt::format(
        "GsProjectionOptions: chart: the radial chart needs a star-shaped object, '{}' is not",
        object.name()));
  }
  if (!sample.X_WO.matrix().allFinite()) {
    throw InputError("GsSample: X_WO: expected finite numbers");
  }
  const Eigen::Matrix3d R_WO = sample.X_WO.linear();
  if ((R_WO.transpose() * R_WO - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R_WO.determinant() < 0.0) {
    throw InputError("GsSample: X_WO: expected a rotation");
  }
  if (sample.grasp.contacts.empty()) {
    throw InputError("GsSample: grasp: expected at least one contact");
  }
  const double rho = object.rho();
  translation_scale_ = options_.translation_weight / (rho * rho);
  contact_scale_ = chart_ == SurfaceChart::kRadial ? options_.contact_weight
                                                   : options_.contact_weight / (rho * rho);
  p_WO_sample_ = sample.X_WO.translation();
  const Eigen::Quaterniond quat(R_WO);
  quat_sample_ << quat.w(), quat.x(), quat.y(), quat.z();

  int offset = kPoseVariables;
  int previous_finger = -1;
  for (std::size_t j = 0; j < sample.grasp.contacts.size(); ++j) {
    const Contact& contact = sample.grasp.contacts[j];
    if (contact.finger < 0 || contact.finger >= hand.num_fingers()) {
      throw InputError(fmt::format("GsSample: grasp.contacts[{}]: finger {} is not in [0, {})",
                                   j, contact.finger, hand.num_fingers()));
    }
    if (contact.finger <= previous_finger) {
      throw InputError(fmt::format(
          "GsSample: grasp.contacts[{}]: expected fingers sorted and unique, got {} after {}",
          j, contact.finger, previous_finger));
    }
    previous_finger = contact.finger;
    if (contact.point.face < 0 || contact.point.face >= object.num_triangles() ||
        !contact.point.p_OS.allFinite()) {
      throw InputError(fmt::format(
          "GsSample: grasp.contacts[{}]: expected a surface point with a face in [0, {})", j,
          object.num_triangles()));
    }
    ContactChart chart;
    chart.finger = contact.finger;
    chart.offset = offset;
    chart.num_joints = hand.num_joints(contact.finger);
    chart.q_mid = hand.MidConfiguration(contact.finger);
    chart.tip_radius = hand.finger(contact.finger).tip_radius;
    if (chart_ == SurfaceChart::kRadial) {
      chart.origin_O = object.reference_point();
      const Eigen::Vector3d d = contact.point.p_OS - chart.origin_O;
      if (d.norm() < 1e-12) {
        throw InputError(fmt::format(
            "GsSample: grasp.contacts[{}]: the point coincides with the reference point", j));
      }
      chart.normal_O = d.normalized();
    } else {
      chart.origin_O = contact.point.p_OS;
      chart.normal_O = object.face_normal(contact.point.face);
    }
    TangentBasis(chart.normal_O, &chart.t1_O, &chart.t2_O);
    contacts_.push_back(chart);
    offset += kChartVariables + chart.num_joints;
  }
  num_variables_ = offset;
  num_constraints_ = 1 + 3 * num_contacts();
  evals_.resize(contacts_.size());
}

Eigen::VectorXd GsProjectionNlp::SamplePoint(const std::vector<FingerJointVector>& q) const {
  DEXPLAN_DEMAND(static_cast<int>(q.size()) == num_contacts());
  Eigen::VectorXd x(num_variables_);
  x.head<3>() = p_WO_sample_;
  x.segment<4>(3) = quat_sample_;
  for (int j = 0; j < num_contacts(); ++j) {
    const ContactChart& chart = contacts_[j];
    DEXPLAN_DEMAND(q[j].size() == chart.num_joints);
    x.segment<2>(chart.offset).setZero();
    x.segment(chart.offset + kChartVariables, chart.num_joints) = q[j];
  }
  return x;
}

void GsProjectionNlp::Bounds(Eigen::VectorXd* x_lower, Eigen::VectorXd* x_upper,
                             Eigen::VectorXd* g_lower, Eigen::VectorXd* g_upper) const {
  constexpr double kInf = 1e20;  // Ipopt's default "no bound"
  x_lower->setConstant(num_variables_, -kInf);
  x_upper->setConstant(num_variables_, kInf);
  g_lower->setZero(num_constraints_);
  (*g_lower)[0] = 1.0;  // unit quaternion; the contact rows are equalities to 0
  *g_upper = *g_lower;
  const double radius = chart_ == SurfaceChart::kRadial
                            ? options_.radial_chart_radius
                            : options_.tangent_chart_radius * object_->rho();
  for (const ContactChart& chart : contacts_) {
    x_lower->segment<2>(chart.offset).setConstant(-radius);
    x_upper->segment<2>(chart.offset).setConstant(radius);
    x_lower->segment(chart.offset + kChartVariables, chart.num_joints) =
        hand_->LowerLimits(chart.finger);
    x_upper->segment(chart.offset + kChartVariables, chart.num_joints) =
        hand_->UpperLimits(chart.finger);
  }
}

bool GsProjectionNlp::EvaluateChart(const ContactChart& chart, const Eigen::Vector2d& u,
                                    ContactEval* eval, SurfacePoint* point) const {
  const std::array<Eigen::Vector3d, 2> e = {chart.t1_O, chart.t2_O};
  if (chart_ == SurfaceChart::kRadial) {
    const Eigen::Vector3d v = chart.normal_O + u[0] * chart.t1_O + u[1] * chart.t2_O;
    const std::optional<SurfacePoint> hit = object_->RadialRayCast(v);
    if (!hit.has_value()) return false;
    const Eigen::Vector3d& n = object_->face_normal(hit->face);
    // On the hit face c(v) = c0 + h v / (n·v), h = n·(c − c0) > 0 for a star-shaped mesh.
    const double h = n.dot(hit->p_OS - chart.origin_O);
    const double s = n.dot(v);
    if (!(h > 0.0) || !(s > 0.0)) return false;
    *point = *hit;
    if (eval != nullptr) {
      eval->c_O = hit->p_OS + chart.tip_radius * n;
      for (int a = 0; a < 2; ++a) {
        eval->dc_du.col(a) = (h / s) * (e[a] - v * (n.dot(e[a]) / s));
      }
      int index = 0;
      for (int a = 0; a < 2; ++a) {
        for (int b = a; b < 2; ++b, ++index) {
          const double na = n.dot(e[a]), nb = n.dot(e[b]);
          eval->d2c[index] =
              h * (-e[a] * nb - e[b] * na) / (s * s) + 2.0 * h * v * (na * nb) / (s * s * s);
        }
      }
    }
    return true;
  }
  // Tangent-plane chart: the line through L along −n0, its crossing nearest to the plane.
  const Eigen::Vector3d L = chart.origin_O + u[0] * chart.t1_O + u[1] * chart.t2_O;
  const Eigen::Vector3d d = -chart.normal_O;
  constexpr double kBarycentricTolerance = 1e-12;
  const std::optional<MeshLineCrossing> crossing =
      object_->NearestLineCrossing(L, d, kBarycentricTolerance);
  if (!crossing.has_value()) return false;
  const double best_t = crossing->t;
  const int best_face = crossing->face;
  const Eigen::Vector3d& n = object_->face_normal(best_face);
  const double nd = n.dot(d);
  if (std::abs(nd) < 1e-9) return false;
  point->p_OS = L + best_t * d;
  point->n_O = n;
  point->face = best_face;
  if (eval != nullptr) {
    eval->c_O = point->p_OS + chart.tip_radius * n;
    for (int a = 0; a < 2; ++a) eval->dc_du.col(a) = e[a] - d * (n.dot(e[a]) / nd);
    for (Eigen::Vector3d& d2 : eval->d2c) d2.setZero();  // c is affine in u on a face
  }
  return true;
}

std::optional<SurfacePoint> GsProjectionNlp::ContactPoint(int j, const Eigen::Vector2d& u) const {
  SurfacePoint point;
  if (!EvaluateChart(contacts_[j], u, nullptr, &point)) return std::nullopt;
  return point;
}

bool GsProjectionNlp::Evaluate(const Eigen::VectorXd& x) {
  if (x_evaluated_.size() == x.size() && x_evaluated_ == x) return evaluation_ok_;
  x_evaluated_ = x;
  evaluation_ok_ = x.allFinite();
  for (int j = 0; j < num_contacts() && evaluation_ok_; ++j) {
    const ContactChart& chart = contacts_[j];
    SurfacePoint point;
    evaluation_ok_ = EvaluateChart(chart, x.segment<2>(chart.offset), &evals_[j], &point);
    if (!evaluation_ok_) break;
    UpdateFingerKinematics(*hand_, chart.finger,
                           x.segment(chart.offset + kChartVariables, chart.num_joints),
                           &evals_[j].kinematics);
  }
  return evaluation_ok_;
}

double GsProjectionNlp::DistanceToSample(const Eigen::VectorXd& x) const {
  double f = translation_scale_ * (x.head<3>() - p_WO_sample_).squaredNorm() +
             4.0 * options_.rotation_weight * (x.segment<4>(3) - quat_sample_).squaredNorm();
  for (const ContactChart& chart : contacts_) {
    f += contact_scale_ * x.segment<2>(chart.offset).squaredNorm();
  }
  return f;
}

Eigen::VectorXd GsProjectionNlp::ObjectiveHessianDiagonal() const {
  Eigen::VectorXd h = Eigen::VectorXd::Zero(num_variables_);
  h.head<3>().setConstant(2.0 * translation_scale_);
  h.segment<4>(3).setConstant(8.0 * options_.rotation_weight);
  for (const ContactChart& chart : contacts_) {
    h.segment<2>(chart.offset).setConstant(2.0 * contact_scale_);
    h.segment(chart.offset + kChartVariables, chart.num_joints)
        .setConstant(2.0 * options_.joint_weight);
  }
  return h;
}

Eigen::Isometry3d GsProjectionNlp::Pose(const Eigen::VectorXd& x) const {
  const Eigen::Quaterniond quat(x[3], x[4], x[5], x[6]);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = quat.normalized().toRotationMatrix();
  X_WO.translation() = x.head<3>();
  return X_WO;
}

bool GsProjectionNlp::Objective(const Eigen::VectorXd& x, double* f) {
  *f = DistanceToSample(x);
  for (const ContactChart& chart : contacts_) {
    *f += options_.joint_weight *
          (x.segment(chart.offset + kChartVariables, chart.num_joints) - chart.q_mid)
              .squaredNorm();
  }
  return std::isfinite(*f);
}

bool GsProjectionNlp::ObjectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) {
  gradient->setZero(num_variables_);
  gradient->head<3>() = 2.0 * translation_scale_ * (x.head<3>() - p_WO_sample_);
  gradient->segment<4>(3) = 8.0 * options_.rotation_weight * (x.segment<4>(3) - quat_sample_);
  for (const ContactChart& chart : contacts_) {
    gradient->segment<2>(chart.offset) = 2.0 * contact_scale_ * x.segment<2>(chart.offset);
    gradient->segment(chart.offset + kChartVariables, chart.num_joints) =
        2.0 * options_.joint_weight *
        (x.segment(chart.offset + kChartVariables, chart.num_joints) - chart.q_mid);
  }
  return gradient->allFinite();
}

bool GsProjectionNlp::Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  if (!Evaluate(x)) return false;
  g->resize(num_constraints_);
  const Eigen::Vector4d quat = x.segment<4>(3);
  (*g)[0] = quat.squaredNorm();
  for (int j = 0; j < num_contacts(); ++j) {
    g->segment<3>(1 + 3 * j) =
        evals_[j].kinematics.p_WT - x.head<3>() - RotateQuadratic(quat, evals_[j].c_O);
  }
  return true;
}

bool GsProjectionNlp::ConstraintJacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J) {
  if (!Evaluate(x)) return false;
  J->setZero(num_constraints_, num_variables_);
  const Eigen::Vector4d quat = x.segment<4>(3);
  J->block<1, 4>(0, 3) = 2.0 * quat.transpose();
  const Eigen::Matrix3d R = RotationQuadratic(quat);
  FingerJacobian J_WT;
  for (int j = 0; j < num_contacts(); ++j) {
    const ContactChart& chart = contacts_[j];
    const int row = 1 + 3 * j;
    J->block<3, 3>(row, 0) = -Eigen::Matrix3d::Identity();
    J->block<3, 4>(row, 3) = -RotateQuadraticJacobian(quat, evals_[j].c_O);
    J->block<3, 2>(row, chart.offset) = -R * evals_[j].dc_du;
    FingertipJacobian(evals_[j].kinematics, &J_WT);
    J->block(row, chart.offset + kChartVariables, 3, chart.num_joints) = J_WT;
  }
  return true;
}

bool GsProjectionNlp::LagrangianHessian(const Eigen::VectorXd& x, double sigma,
                                        const Eigen::VectorXd& lambda, Eigen::MatrixXd* H) {
  if (!Evaluate(x)) return false;
  H->setZero(num_variables_, num_variables_);
  const Eigen::Vector4d quat = x.segment<4>(3);
  for (int k = 0; k < 3; ++k) (*H)(k, k) = 2.0 * sigma * translation_scale_;
  H->block<4, 4>(3, 3) +=
      (8.0 * sigma * options_.rotation_weight + 2.0 * lambda[0]) * Eigen::Matrix4d::Identity();
  for (int j = 0; j < num_contacts(); ++j) {
    const ContactChart& chart = contacts_[j];
    const ContactEval& eval = evals_[j];
    const Eigen::Vector3d mu = lambda.segment<3>(1 + 3 * j);
    const int u = chart.offset;
    const int q = chart.offset + kChartVariables;
    // −μ·R(quat) c(u): quat–quat, quat–u, u–u blocks.
    H->block<4, 4>(3, 3) -= RotateQuadraticHessian(eval.c_O, mu);
    for (int a = 0; a < 2; ++a) {
      const Eigen::Matrix<double, 1, 4> cross =
          -mu.transpose() * RotateQuadraticJacobian(quat, eval.dc_du.col(a));
      H->block<1, 4>(u + a, 3) = cross;
      H->block<4, 1>(3, u + a) = cross.transpose();
    }
    const Eigen::Matrix3d R = RotationQuadratic(quat);
    const double uu[3] = {-mu.dot(R * eval.d2c[0]), -mu.dot(R * eval.d2c[1]),
                          -mu.dot(R * eval.d2c[2])};
    (*H)(u, u) += uu[0] + 2.0 * sigma * contact_scale_;
    (*H)(u, u + 1) += uu[1];
    (*H)(u + 1, u) += uu[1];
    (*H)(u + 1, u + 1) += uu[2] + 2.0 * sigma * contact_scale_;
    // μ·fk(q).
    FingerHessian H_fk;
    FingertipHessian(eval.kinematics, mu, &H_fk);
    const int n = chart.num_joints;
    H->block(q, q, n, n) += H_fk;
    for (int k = 0; k < n; ++k) (*H)(q + k, q + k) += 2.0 * sigma * options_.joint_weight;
  }
  return H->allFinite();
}

std::vector<std::pair<int, int>> GsProjectionNlp::JacobianStructure() const {
  std::vector<std::pair<int, int>> entries;
  for (int k = 3; k < kPoseVariables; ++k) entries.emplace_back(0, k);
  for (int j = 0; j < num_contacts(); ++j) {
    const ContactChart& chart = contacts_[j];
    for (int r = 1 + 3 * j; r < 4 + 3 * j; ++r) {
      for (int k = 0; k < kPoseVariables; ++k) entries.emplace_back(r, k);
      for (int k = 0; k < kChartVariables + chart.num_joints; ++k) {
        entries.emplace_back(r, chart.offset + k);
      }
    }
  }
  return entries;
}

std::vector<std::pair<int, int>> GsProjectionNlp::HessianStructure() const {
  std::vector<std::pair<int, int>> entries;
  for (int k = 0; k < 3; ++k) entries.emplace_back(k, k);
  for (int r = 3; r < kPoseVariables; ++r) {
    for (int c = 3; c <= r; ++c) entries.emplace_back(r, c);
  }
  for (const ContactChart& chart : contacts_) {
    const int u = chart.offset;
    for (int a = 0; a < 2; ++a) {
      for (int c = 3; c < kPoseVariables; ++c) entries.emplace_back(u + a, c);
      for (int b = 0; b <= a; ++b) entries.emplace_back(u + a, u + b);
    }
    const int q = chart.offset + kChartVariables;
    for (int i = 0; i < chart.num_joints; ++i) {
      for (int k = 0; k <= i; ++k) entries.emplace_back(q + i, q + k);
    }
  }
  return entries;
}

bool GsProjectionNlp::OnIteration(int, double, double, double) {
  return stop_ == nullptr || !*stop_ || !(*stop_)();
}

struct GsProjector::Impl {
  // The application's solver structures go with it (MUMPS' among them): under the lock.
  ~Impl() {
    const std::lock_guard<std::mutex> lock(internal::IpoptMutex());
    app = nullptr;
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

GsProjector::GsProjector(const HandModel& hand, const ObjectModel& object,
                         const GsProjectionOptions& options)
    : hand_(&hand), object_(&object), options_(options), impl_(std::make_unique<Impl>()) {
  options_.Validate();
  // The initial joints need only be near: one Gauss–Newton attempt, no restarts or
  // closest-point descent (a randomly sampled contact is often out of reach).
  FingerIkOptions ik_options;
  ik_options.max_restarts = 0;
  ik_options.descent_damping = 0.0;
  for (int i = 0; i < hand.num_fingers(); ++i) {
    ik_.push_back(std::make_unique<FastFingerIk>(hand, i, ik_options));
  }
  impl_->app = internal::MakeIpoptApplication(
      internal::ResidualSolveOptions(options_.max_iterations, 1e-8, 1e-6, options_.tolerance),
      "GsProjector");
}

GsProjector::~GsProjector() = default;

GsProjectionResult GsProjector::Project(const GsSample& sample) {
  GsProjectionNlp nlp(*hand_, *object_, sample, options_);
  // Joints from the fast IK of the sampled contacts (the closest configuration when a
  // contact is out of reach).
  std::vector<FingerJointVector> q0;
  double sample_residual = 0.0;
  for (const Contact& contact : sample.grasp.contacts) {
    const Eigen::Vector3d p_WC =
        sample.X_WO *
        hand_->finger(contact.finger).TipCentreAt(contact.point.p_OS, contact.point.n_O);
    const FingerIkResult ik =
        ik_[contact.finger]->Solve(p_WC, hand_->MidConfiguration(contact.finger));
    q0.push_back(ik.q);
    sample_residual = std::max(
        sample_residual, ik.status == SolverStatus::kSuccess
                             ? ik.residual
                             : std::numeric_limits<double>::infinity());
  }
  if (options_.return_feasible_samples && sample_residual <= options_.tolerance) {
    GsProjectionResult result;
    result.status = SolverStatus::kSuccess;
    result.converged = true;
    result.X_WO = sample.X_WO;
    result.grasp = sample.grasp;
    result.q = std::move(q0);
    result.residual = sample_residual;
    return result;
  }
  const Eigen::VectorXd x0 = nlp.SamplePoint(q0);
  int newton_iterations = 0;
  if (options_.method == ProjectionMethod::kNewton) {
    std::optional<GsProjectionResult> newton = ProjectNewton(nlp, sample, x0);
    if (newton && newton->status == SolverStatus::kSuccess) return *newton;
    if (newton) newton_iterations = newton->newton_iterations;
  }
  Ipopt::SmartPtr<internal::IpoptBridge> bridge = new internal::IpoptBridge(&nlp);
  bridge->set_starting_point(x0);
  nlp.set_stop(&stop_);
  std::unique_lock<std::mutex> lock(internal::IpoptMutex());
  const Ipopt::ApplicationReturnStatus status = impl_->app->OptimizeTNLP(bridge);
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl_->app->Statistics();
  const int iterations = IsValid(stats) ? stats->IterationCount() : 0;
  lock.unlock();
  GsProjectionResult result = ResultAt(nlp, sample, bridge->x());
  result.iterations = iterations;
  result.converged = internal::ToSolverStatus(status) == SolverStatus::kSuccess;
  result.status = internal::ResidualStatus(status, result.residual, options_.tolerance);
  result.newton_iterations = newton_iterations;
  return result;
}

GsProjectionResult GsProjector::ResultAt(GsProjectionNlp& nlp, const GsSample& sample,
                                         const Eigen::VectorXd& x) const {
  GsProjectionResult result;
  result.X_WO = nlp.Pose(x);
  result.distance = nlp.DistanceToSample(x);
  result.residual = 0.0;
  bool on_surface = true;
  for (int j = 0; j < nlp.num_contacts(); ++j) {
    const int finger = sample.grasp.contacts[j].finger;
    const int offset = nlp.contact_offset(j);
    FingerJointVector q = x.segment(offset + 2, hand_->num_joints(finger));
    q = q.cwiseMax(hand_->LowerLimits(finger)).cwiseMin(hand_->UpperLimits(finger));
    result.q.push_back(q);
    std::optional<SurfacePoint> point = nlp.ContactPoint(j, x.segment<2>(offset));
    Contact contact;
    contact.finger = finger;
    if (point.has_value()) {
      contact.point = *point;
      const double distance =
          (FingertipPosition(*hand_, finger, q) -
           result.X_WO * hand_->finger(finger).TipCentreAt(point->p_OS, point->n_O))
              .norm();
      result.residual = std::max(result.residual, distance);
    } else {
      contact.point = sample.grasp.contacts[j].point;
      on_surface = false;
    }
    result.grasp.contacts.push_back(contact);
  }
  if (!on_surface || !std::isfinite(result.residual)) {
    result.residual = std::numeric_limits<double>::infinity();
  }
  result.status = result.residual <= options_.tolerance ? SolverStatus::kSuccess
                                                        : SolverStatus::kInfeasible;
  return result;
}

// Newton on the KKT conditions of min f(x) s.t. g(x) = b (ProjectionMethod::kNewton). With
// f's constant diagonal Hessian H and g's Jacobian J, the Gauss–Newton step solves
//   H dx + Jᵀ λ = −∇f,  J dx = b − g
// by its Schur complement (J H⁻¹ Jᵀ) λ = (g − b) − J H⁻¹ ∇f, dx = −H⁻¹ (∇f + Jᵀ λ), over
// the free variables (those not fixed at a bound); its λ estimates the multipliers. The SQP
// step solves the same system with the Lagrangian's exact Hessian at the last multipliers
// in place of H (a dense LU of the free variables and constraints). Each iteration tries the
// SQP step, then the Gauss–Newton one, clamped to the bounds and halved, at most 8 times,
// until the merit f + ν |g − b|₁ decreases (ν above the multipliers, so that the merit's
// minimum is the KKT point); a step that leaves a chart is halved too. Variables a step
// clamps are fixed; a fixed one is freed when the Lagrangian's gradient points into the box.
// Last, minimum-norm steps (∇f left out) restore feasibility to the target.
std::optional<GsProjectionResult> GsProjector::ProjectNewton(GsProjectionNlp& nlp,
                                                             const GsSample& sample,
                                                             const Eigen::VectorXd& x0) const {
  const int n = nlp.num_variables();
  const int m = nlp.num_constraints();
  Eigen::VectorXd lower, upper, g_lower, g_upper;
  nlp.Bounds(&lower, &upper, &g_lower, &g_upper);
  const Eigen::VectorXd h_inv = nlp.ObjectiveHessianDiagonal().cwiseInverse();
  // The target of the violation: a tenth of the tolerance, so that the clamped joints and
  // the renormalised quaternion of the result still meet it.
  const double target = 0.1 * options_.tolerance;
  constexpr double kStepTolerance = 1e-10;
  constexpr int kMaxHalvings = 8;
  constexpr int kRestorationSteps = 5;

  Eigen::VectorXd x = x0.cwiseMax(lower).cwiseMin(upper);
  std::vector<bool> fixed(n, false);
  Eigen::VectorXd g(m), gradient(n), dx(n), x_new(n), g_new(m);
  Eigen::MatrixXd J(m, n);
  if (!nlp.Constraints(x, &g)) return std::nullopt;
  double f = 0.0;
  if (!nlp.Objective(x, &f)) return std::nullopt;
  double nu = 0.0;
  // The free variables' H⁻¹, the Schur complement's factorisation and the multipliers of
  // the last step (with or without ∇f).
  Eigen::VectorXd h_free(n), last_lambda, sqp_dx(n), sqp_lambda(m);
  Eigen::MatrixXd HL(n, n);
  bool release = true;
  std::function<bool(bool)> newton_step = [&](bool with_gradient) -> bool {
    if (!nlp.ConstraintJacobian(x, &J)) return false;
    if (with_gradient && !nlp.ObjectiveGradient(x, &gradient)) return false;
    for (int i = 0; i < n; ++i) h_free[i] = fixed[i] ? 0.0 : h_inv[i];
    const Eigen::MatrixXd JH = J * h_free.asDiagonal();
    Eigen::MatrixXd S = JH * J.transpose();
    S.diagonal().array() += 1e-14 * std::max(1.0, S.diagonal().maxCoeff());
    const Eigen::LDLT<Eigen::MatrixXd> schur(S);
    if (schur.info() != Eigen::Success) return false;
    Eigen::VectorXd rhs = g - g_lower;
    if (with_gradient) rhs -= JH * gradient;
    const Eigen::VectorXd lambda = schur.solve(rhs);
    if (with_gradient && release) {
      // A variable fixed at a bound is freed when the Lagrangian's gradient points into
      // the box (its bound multiplier would be negative): the step then recomputes.
      const Eigen::VectorXd r = gradient + J.transpose() * lambda;
      bool released = false;
      for (int i = 0; i < n; ++i) {
        if (fixed[i] && ((x[i] <= lower[i] && r[i] < 0.0) || (x[i] >= upper[i] && r[i] > 0.0))) {
          fixed[i] = false;
          released = true;
        }
      }
      if (released) {
        release = false;
        const bool ok = newton_step(true);
        release = true;
        return ok;
      }
    }
    dx = with_gradient ? Eigen::VectorXd(-h_free.cwiseProduct(gradient + J.transpose() * lambda))
                       : Eigen::VectorXd(-h_free.cwiseProduct(J.transpose() * lambda));
    if (with_gradient) {
      nu = std::max(nu, 2.0 * lambda.lpNorm<Eigen::Infinity>() + 1e-6);
      last_lambda = lambda;
    }
    return dx.allFinite();
  };
  // The SQP step with the Lagrangian's exact Hessian at the last multipliers, over the free
  // variables: quadratic convergence near the KKT point, where the Gauss–Newton step
  // converges only linearly.
  auto sqp_step = [&] {
    if (last_lambda.size() != m || !nlp.LagrangianHessian(x, 1.0, last_lambda, &HL)) return false;
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      if (!fixed[i]) free.push_back(i);
    }
    const int nf = static_cast<int>(free.size());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nf + m, nf + m);
    Eigen::VectorXd rhs(nf + m);
    for (int a = 0; a < nf; ++a) {
      for (int b = 0; b < nf; ++b) K(a, b) = HL(free[a], free[b]);
      for (int r = 0; r < m; ++r) K(nf + r, a) = K(a, nf + r) = J(r, free[a]);
      rhs[a] = -gradient[free[a]];
    }
    rhs.tail(m) = -(g - g_lower);
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(K);
    const Eigen::VectorXd sol = lu.solve(rhs);
    if (!sol.allFinite()) return false;
    sqp_dx.setZero(n);
    for (int a = 0; a < nf; ++a) sqp_dx[free[a]] = sol[a];
    sqp_lambda = sol.tail(m);
    return true;
  };
  auto fix_clamped = [&] {
    for (int i = 0; i < n; ++i) {
      if (x[i] <= lower[i] || x[i] >= upper[i]) fixed[i] = true;
    }
  };
  int iteration = 0;
  bool converged = false;
  for (; iteration < options_.newton_max_iterations; ++iteration) {
    if (!newton_step(true)) break;
    const double violation = (g - g_lower).lpNorm<1>();
    if ((g - g_lower).lpNorm<Eigen::Infinity>() <= target &&
        dx.lpNorm<Eigen::Infinity>() <= kStepTolerance) {
      converged = true;
      break;
    }
    const double merit = f + nu * violation;
    double f_new = 0.0;
    auto line_search = [&](const Eigen::VectorXd& step) {
      double alpha = 1.0;
      for (int halving = 0; halving <= kMaxHalvings; ++halving, alpha *= 0.5) {
        x_new = (x + alpha * step).cwiseMax(lower).cwiseMin(upper);
        if (!nlp.Constraints(x_new, &g_new) || !nlp.Objective(x_new, &f_new)) continue;
        if (f_new + nu * (g_new - g_lower).lpNorm<1>() < merit) return true;
      }
      return false;
    };
    // The exact-Hessian step first (the Gauss–Newton one above set the multipliers), the
    // Gauss–Newton step where it does not lower the merit.
    bool accepted = sqp_step() && line_search(sqp_dx);
    if (accepted) {
      last_lambda = sqp_lambda;
    } else {
      accepted = line_search(dx);
    }
    if (!accepted) break;
    x = x_new;
    g = g_new;
    f = f_new;
    fix_clamped();
  }
  for (int step = 0; step < kRestorationSteps &&
                     (g - g_lower).lpNorm<Eigen::Infinity>() > target;
       ++step) {
    if (!newton_step(false)) break;
    x_new = (x + dx).cwiseMax(lower).cwiseMin(upper);
    if (!nlp.Constraints(x_new, &g_new)) break;
    x = x_new;
    g = g_new;
    fix_clamped();
  }
  GsProjectionResult result = ResultAt(nlp, sample, x);
  result.newton = result.status == SolverStatus::kSuccess;
  result.converged = converged;
  result.newton_iterations = iteration;
  return result;
}

}  // namespace dexplan
