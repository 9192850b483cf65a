// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/hand_model.h"
#include "core/object_model.h"
#include "core/problem.h"
#include "solvers/finger_ik.h"
#include "solvers/ipopt_nlp.h"
#include "solvers/solver_status.h"

namespace dexplan {

template <typename Options>
class OptionTable;

/// How a contact's surface parameters map to a surface point (DESIGN.md §3).
enum class SurfaceChart {
  kAuto,          ///< kRadial for star-shaped objects, kTangentPlane otherwise
  /// Star-shaped objects: u ∈ R² are coordinates in the plane tangent to the unit sphere at
  /// the sampled direction d (from the reference point c); the contact is the radial ray
  /// cast of d + u₁t₁ + u₂t₂.
  kRadial,
  /// Any closed mesh: u ∈ R² (m) are coordinates in the tangent plane of the sampled face at
  /// the sampled point; the contact is where the line through that plane point along the
  /// face normal meets the mesh (the crossing nearest to the plane).
  kTangentPlane,
};

/// How GsProjector finds the projection.
enum class ProjectionMethod {
  /// Ipopt solves GsProjectionNlp (DESIGN.md §3), exact Hessian, MUMPS.
  kIpopt,
  /// Newton steps on the NLP's KKT conditions: each iteration computes the step with the
  /// objective's Hessian alone (constant, diagonal: a Schur complement over the
  /// constraints), which gives the multipliers, then tries the step with the Lagrangian's
  /// exact Hessian at those multipliers (quadratic convergence near the KKT point),
  /// keeping whichever lowers the merit f + nu |g - b|_1. Bounds are held by clamping; a
  /// variable that reaches its bound is fixed there until its bound multiplier turns
  /// negative. Ipopt from the sample when the steps do not reach `tolerance`. It never
  /// calls MUMPS: each step is a small dense solve.
  kNewton,
};

/// Options of the GS_k^I sample projection.
struct GsProjectionOptions {
  /// Weight of |p_WO − p_WO_sample|² / rho² in the distance to the sample.
  double translation_weight = 1.0;
  /// Weight of 4 |quat − quat_sample|² (≈ the squared rotation angle, rad²).
  double rotation_weight = 1.0;
  /// Weight of |u|² per contact (radial chart: ≈ squared angle of the direction change,
  /// rad²; tangent-plane chart: |u|² / rho²).
  double contact_weight = 1.0;
  /// Weight of |q − q_mid|² (rad²) per grasping finger: a small pull to mid-range that
  /// makes the joints of redundant fingers well defined.
  double joint_weight = 1e-3;
  /// Bound on each radial chart coordinate (1 ≈ 45 degrees from the sampled direction).
  double radial_chart_radius = 0.6;
  /// Bound on each tangent-plane chart coordinate, as a fraction of rho.
  double tangent_chart_radius = 0.25;
  SurfaceChart chart = SurfaceChart::kAuto;
  /// Success: every grasping fingertip within this distance (m) of its contact point.
  double tolerance = 1e-8;
  /// Iteration limit of one Ipopt solve.
  int max_iterations = 200;
  ProjectionMethod method = ProjectionMethod::kIpopt;
  /// Iteration limit of the Newton projection (kNewton) before it hands over to Ipopt.
  int newton_max_iterations = 30;
  /// A sample that already satisfies the constraints (the fast IK that seeds Ipopt reaches
  /// every sampled contact within `tolerance`) is its own projection, at distance 0: return
  /// it without running Ipopt. Many of the planner's samples are such, and each would
  /// otherwise cost a full Ipopt solve (docs/BENCHMARKS.md, "Sampling").
  bool return_feasible_samples = true;

  /// Throws InputError naming the bad field under `where` if a weight is negative or
  /// non-finite, the translation/rotation/contact weights are not all positive, a radius or
  /// the tolerance is not positive, or max_iterations < 1.
  void Validate(const std::string& where = "GsProjectionOptions") const;
};

/// The fields of GsProjectionOptions: YAML keys and accepted values (core/option_table.h).
const OptionTable<GsProjectionOptions>& GsProjectionOptionsTable();

/// A random sample to project: an object pose and, per grasping finger (the set I, any
/// non-empty subset of the hand's fingers), a surface point whose surface parameters seed
/// the chart of that contact (e.g. from ObjectModel::SampleSurface or a radial ray cast of a
/// random direction).
struct GsSample {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Grasp grasp;  ///< one contact per finger of I, sorted by finger index
};

/// Result of a projection.
struct GsProjectionResult {
  /// kSuccess: every fingertip of I is within `tolerance` of its contact (joints within
  /// limits, contacts on the surface by construction). kNumericalFailure: a contact's chart
  /// misses the surface at Ipopt's point, or Ipopt broke down. Otherwise Ipopt's status
  /// (internal::ResidualStatus): kInfeasible if it found no feasible point, stalled, or
  /// converged to its own tolerance but not to ours; kMaxIterations at the iteration limit.
  SolverStatus status = SolverStatus::kNumericalFailure;
  /// True if Ipopt also reached its optimality tolerance (the result is a local minimum of
  /// the distance to the sample, not only feasible).
  bool converged = false;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< projected object pose
  Grasp grasp;  ///< projected contacts (object frame, on the mesh), same fingers as the sample
  std::vector<FingerJointVector> q;  ///< q[j]: joints of finger grasp.contacts[j].finger
  /// Largest distance (m) from a grasping fingertip to its contact point in W.
  double residual = 0.0;
  /// Weighted distance to the sample (the NLP objective without the joint term).
  double distance = 0.0;
  int iterations = 0;  ///< Ipopt iterations (0: the sample was feasible, Ipopt did not run)
  /// The Newton projection's iterations (kNewton), and whether its point is the result
  /// (false: the sample was feasible, or Ipopt took over).
  int newton_iterations = 0;
  bool newton = false;
};

/// The sample-projection NLP of DESIGN.md §3 for one sample, with exact first and second
/// derivatives. Variables x = [p_WO (3), quat_WO (4: w, x, y, z), then per contact j: u_j (2),
/// q_j (the finger's joints)]. Constraints: |quat|² = 1, then per contact
/// fk_j(q_j) − p_WO − R(quat) c_j(u_j) = 0 (3 rows; R(quat) is the homogeneous quadratic
/// rotation form, equal to the rotation matrix at unit norm; c_j(u_j) is the tip point's
/// target, the contact point plus the finger's tip radius times its face normal,
/// FingerModel::TipCentreAt). Bounds: joint limits and the
/// chart radius. GsProjector hands this to Ipopt through the DenseNlp bridge (sparse
/// structure: JacobianStructure(), HessianStructure()); it is public for derivative tests.
/// The hand and object must outlive it.
class GsProjectionNlp final : public DenseNlp {
 public:
  /// Throws InputError if the sample is malformed (empty grasp, finger index out of range
  /// or repeated, contacts not sorted, non-finite pose, face index out of range) or if the
  /// radial chart is requested for an object that is not star-shaped.
  GsProjectionNlp(const HandModel& hand, const ObjectModel& object, const GsSample& sample,
                  const GsProjectionOptions& options);

  int num_variables() const override { return num_variables_; }
  int num_constraints() const override { return num_constraints_; }
  int num_contacts() const { return static_cast<int>(contacts_.size()); }
  /// The chart actually used (kRadial or kTangentPlane).
  SurfaceChart chart() const { return chart_; }
  /// Offset of contact j's block [u_j, q_j] in x.
  int contact_offset(int j) const { return contacts_[j].offset; }

  /// The sample as a point of x (u = 0) with the given joints per contact.
  Eigen::VectorXd SamplePoint(const std::vector<FingerJointVector>& q) const;
  /// Joint limits and chart radii on x; g = (1, 0, ..., 0) exactly.
  void Bounds(Eigen::VectorXd* x_lower, Eigen::VectorXd* x_upper, Eigen::VectorXd* g_lower,
              Eigen::VectorXd* g_upper) const override;

  /// Each returns false if a contact's chart has no surface point at x (a tangent-plane line
  /// that misses the mesh); Ipopt then shortens its step.
  bool Objective(const Eigen::VectorXd& x, double* f) override;
  bool ObjectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) override;
  bool Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) override;
  /// Dense m x n constraint Jacobian.
  bool ConstraintJacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J) override;
  /// Dense symmetric n x n Hessian of σ f + λᵀ g.
  bool LagrangianHessian(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                         Eigen::MatrixXd* H) override;
  /// Structural nonzeros (row, col) of the Jacobian, and of the Hessian's lower triangle.
  std::vector<std::pair<int, int>> JacobianStructure() const override;
  std::vector<std::pair<int, int>> HessianStructure() const override;

  /// The surface point of contact j at chart coordinates u (nullopt: the chart misses).
  std::optional<SurfacePoint> ContactPoint(int j, const Eigen::Vector2d& u) const;
  /// Weighted distance of x to the sample (the objective without the joint term).
  double DistanceToSample(const Eigen::VectorXd& x) const;
  /// Object pose of x (quaternion normalised).
  Eigen::Isometry3d Pose(const Eigen::VectorXd& x) const;
  /// The objective's Hessian: constant and diagonal (every term is a weighted square of one
  /// variable's offset).
  Eigen::VectorXd ObjectiveHessianDiagonal() const;

  /// If set, polled at every Ipopt iteration: returning true stops the solve (Ipopt's
  /// User_Requested_Stop). `stop` must outlive the NLP.
  void set_stop(const std::function<bool()>* stop) { stop_ = stop; }
  bool OnIteration(int iteration, double objective, double primal_infeasibility,
                   double dual_infeasibility) override;

 private:
  struct ContactChart {
    int finger = 0;
    int offset = 0;      // index of u in x; q follows
    int num_joints = 0;
    Eigen::Vector3d origin_O;   // radial: reference point; tangent plane: sampled point
    Eigen::Vector3d normal_O;   // radial: sampled direction d; tangent plane: face normal
    Eigen::Vector3d t1_O, t2_O;
    FingerJointVector q_mid;
    double tip_radius = 0.0;    // the finger's fingertip sphere radius
  };
  struct ContactEval {
    // The tip point's target: the contact point plus tip_radius times its face normal (the
    // normal is constant on a face, so the derivatives are the contact point's).
    Eigen::Vector3d c_O;
    Eigen::Matrix<double, 3, 2> dc_du;    // ∂c/∂u
    std::array<Eigen::Vector3d, 3> d2c;   // ∂²c/∂u₁², ∂²c/∂u₁∂u₂, ∂²c/∂u₂²
    FingerData kinematics;
  };
  bool Evaluate(const Eigen::VectorXd& x);
  bool EvaluateChart(const ContactChart& chart, const Eigen::Vector2d& u, ContactEval* eval,
                     SurfacePoint* point) const;

  const HandModel* hand_;
  const ObjectModel* object_;
  GsProjectionOptions options_;
  SurfaceChart chart_;
  Eigen::Vector3d p_WO_sample_;
  Eigen::Vector4d quat_sample_;
  std::vector<ContactChart> contacts_;
  int num_variables_ = 0;
  int num_constraints_ = 0;
  double translation_scale_ = 1.0;  // translation_weight / rho²
  double contact_scale_ = 1.0;      // contact_weight (/ rho² for the tangent-plane chart)
  Eigen::VectorXd x_evaluated_;
  bool evaluation_ok_ = false;
  std::vector<ContactEval> evals_;
  const std::function<bool()>* stop_ = nullptr;
};

/// Projects random samples onto GS_k^I (DESIGN.md §3, "Sample projection"; the seed
/// method's sampler): from a random object pose and random surface parameters of the
/// grasping fingers, finds the nearest configuration (object pose, contacts, joints of the
/// fingers in I) with every grasping fingertip on its contact point in W, joints within
/// limits and contacts on the surface, by solving GsProjectionNlp with Ipopt (exact
/// Hessian, MUMPS) from the sample, the joints initialised by FastFingerIk. It does not
/// check force closure or collisions: the caller accepts a projected sample only after
/// those pass. One IpoptApplication per projector; not thread-safe (Ipopt 3.11 + MUMPS).
/// The hand and object must outlive the projector.
class GsProjector {
 public:
  /// Throws InputError if `options` are invalid.
  GsProjector(const HandModel& hand, const ObjectModel& object,
              const GsProjectionOptions& options = {});
  ~GsProjector();
  GsProjector(const GsProjector&) = delete;
  GsProjector& operator=(const GsProjector&) = delete;

  /// Projects one sample. Throws InputError for a malformed sample (see GsProjectionNlp).
  /// Deterministic: the same sample gives the same result, unless the stop predicate cut
  /// the solve short.
  GsProjectionResult Project(const GsSample& sample);

  /// A predicate polled at every Ipopt iteration of Project(): when it returns true, the
  /// solve stops at its current point, which is judged like any other (usually
  /// kMaxIterations). Lets a planner's time limit bound a projection. Empty: never stops.
  void SetStop(std::function<bool()> stop) { stop_ = std::move(stop); }

  const GsProjectionOptions& options() const { return options_; }

 private:
  struct Impl;
  // The result at x of the NLP (pose, contacts on the surface, joints clamped to their
  // limits, residual, status from Ipopt's `ipopt_status` or, for the Newton point, from the
  // residual alone).
  GsProjectionResult ResultAt(GsProjectionNlp& nlp, const GsSample& sample,
                              const Eigen::VectorXd& x) const;
  // The Newton projection from x0 (kNewton); nullopt when it does not reach the tolerance.
  std::optional<GsProjectionResult> ProjectNewton(GsProjectionNlp& nlp, const GsSample& sample,
                                                  const Eigen::VectorXd& x0) const;
  const HandModel* hand_;
  const ObjectModel* object_;
  GsProjectionOptions options_;
  std::vector<std::unique_ptr<FastFingerIk>> ik_;
  std::unique_ptr<Impl> impl_;
  std::function<bool()> stop_;
};

}  // namespace dexplan
