// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/hand_model.h"
#include "solvers/solver_status.h"

namespace dexplan {

template <typename Options>
class OptionTable;

/// Options of the finger inverse-kinematics solvers (DESIGN.md §3, "Finger IK"). One struct
/// serves every backend; each field says which backend reads it.
struct FingerIkOptions {
  /// Success when the fingertip is within this distance (m) of the target. All backends.
  double tolerance = 1e-9;
  /// Iterations of one fast (Levenberg–Marquardt) attempt.
  int max_iterations = 40;
  /// Extra fast attempts, each from a fixed Halton point of the joint box, made after the
  /// attempt from the reference configuration stalls. They make cold solves reliable.
  int max_restarts = 8;
  /// Initial Levenberg–Marquardt damping (m²) of the fast backend; adapted per step.
  double initial_damping = 1e-8;
  /// Damping (m²) at which a fast attempt counts as stalled.
  double max_damping = 1.0;
  /// Largest joint move (rad) of one fast step (a trust region; larger steps are scaled).
  double max_step = 0.3;
  /// Damping (m², about 1–4x the squared link lengths) of the gradient-like descent passes
  /// the fast backend runs when no Gauss–Newton attempt reaches the target, to find the
  /// closest reachable point; 0 disables them.
  double descent_damping = 1e-2;
  /// Iteration limit of one Ipopt solve.
  int ipopt_max_iterations = 100;
  /// Ipopt backend: warm-start a solve from the previous solve's primal-dual point
  /// (`warm_start_init_point yes`, small `mu_init`) when that solve succeeded.
  bool ipopt_warm_start = true;
  /// CombinedFingerIk: run the Ipopt fallback only when the fast backend's closest
  /// configuration leaves the fingertip within this distance (m) of the target (a near
  /// miss). Further away the fast backend's descent passes have already found the closest
  /// reachable point, so Ipopt cannot do better and would only cost a full solve
  /// (docs/BENCHMARKS.md, "IK fallback"). Infinity always runs the fallback.
  double fallback_max_residual = 1e-4;
  /// Fast backend: a target farther from the finger's first joint than the chain can reach
  /// (the sum of its link offsets) fails at once, with `q` = the clamped reference and
  /// `residual` = the distance beyond reach (a lower bound on the closest residual), instead
  /// of running every restart and descent pass to find the closest configuration. Transfer
  /// and regrasp checks ask for many such targets. false: always the closest configuration.
  bool quick_out_of_reach = true;

  /// Throws InputError naming the bad field under `where` (`where.max_step: expected ...`)
  /// if a value is out of its range (FingerIkOptionsTable()) or `max_damping` <
  /// `initial_damping`.
  void Validate(const std::string& where = "FingerIkOptions") const;
};

/// The fields of FingerIkOptions: YAML keys and accepted ranges (core/option_table.h).
const OptionTable<FingerIkOptions>& FingerIkOptionsTable();

/// Result of one finger IK solve.
struct FingerIkResult {
  /// kSuccess: |fk(q) − target| ≤ tolerance with q within limits. kInfeasible: no attempt
  /// reached the target; `q` is the closest configuration found (the target is out of reach
  /// of the chain within its limits, as far as the local solver can tell). kMaxIterations:
  /// stopped while still making progress. kNumericalFailure: non-finite input or breakdown.
  SolverStatus status = SolverStatus::kNumericalFailure;
  FingerJointVector q;          ///< joint configuration (rad), always within limits
  double residual = 0.0;        ///< |fk(q) − target| (m)
  int iterations = 0;           ///< iterations over all attempts (Ipopt: its iteration count)
  int attempts = 0;             ///< fast backend: attempts made (1 + restarts used)
  bool used_fallback = false;   ///< CombinedFingerIk: the Ipopt fallback ran
};

/// Inverse kinematics of one finger: `min |q − q_ref|² s.t. fk(q) = p_WT_target,
/// q_lo ≤ q ≤ q_hi` (DESIGN.md §3). The fingertip is the sharp tip point of the chain
/// (HandModel). A solver is bound to one finger of a hand that must outlive it. Solvers
/// keep preallocated workspaces and are therefore not thread-safe; use one per thread
/// (the Ipopt-based ones: one per process, see IpoptFingerIk).
class FingerIkSolver {
 public:
  FingerIkSolver(const HandModel& hand, int finger, const FingerIkOptions& options);
  virtual ~FingerIkSolver();
  FingerIkSolver(const FingerIkSolver&) = delete;
  FingerIkSolver& operator=(const FingerIkSolver&) = delete;

  /// Solves for the fingertip target `p_WT_target` (world frame, m). `q_ref` (size = the
  /// finger's joint count, rad) is both the reference of the objective and the initial
  /// guess: pass the previous solution when stepping along a path (warm start), the
  /// mid-range configuration for a cold solve. A target out of reach is a status, never an
  /// exception. Precondition (DEXPLAN_DEMAND): q_ref has the finger's joint count.
  virtual FingerIkResult Solve(const Eigen::Vector3d& p_WT_target,
                               const FingerJointVector& q_ref) = 0;

  const HandModel& hand() const { return *hand_; }
  int finger() const { return finger_; }
  const FingerIkOptions& options() const { return options_; }

 protected:
  const HandModel* hand_;
  int finger_;
  FingerIkOptions options_;
};

/// The fast backend: a bounded Levenberg–Marquardt (damped least squares) iteration in
/// Eigen on the fingertip residual, with an active set that holds joints at the limits they
/// press against, starting at q_ref; if an attempt stalls, restarts from a fixed list of
/// Halton points of the joint box and keeps the closest result; if none reaches the target,
/// repeats from q_ref and the seeds with a heavily damped (gradient-like) descent first, so
/// that an out-of-reach target gets the closest reachable point. For redundant chains
/// (more than 3 joints) each solution is then moved towards q_ref by sequential quadratic
/// programming on `min |q − q_ref|² s.t. fk(q) = target` (Nocedal & Wright, Numerical
/// Optimization, 2nd ed., §18.1: Newton steps on the optimality conditions with the exact
/// Hessian of the Lagrangian, by the null-space method; joints held at the limits they
/// press against), keeping the closest iterate that meets the tolerance: a local
/// minimum-distance solution (IpoptFingerIk solves the same problem with Ipopt). No heap
/// allocation per solve.
class FastFingerIk final : public FingerIkSolver {
 public:
  /// Throws InputError if `options` are invalid; DEXPLAN_DEMAND on a bad finger index.
  FastFingerIk(const HandModel& hand, int finger, const FingerIkOptions& options = {});
  FingerIkResult Solve(const Eigen::Vector3d& p_WT_target,
                       const FingerJointVector& q_ref) override;

 private:
  struct Attempt {
    double residual;
    int iterations;
    bool stalled;
  };
  // One LM attempt from q (clamped into the box), updated in place.
  Attempt Run(const Eigen::Vector3d& p_WT_target, const FingerJointVector& q_ref,
              double damping_floor, int max_iterations, FingerJointVector* q);
  // Redundant chains: moves the solution q (data_ holds its kinematics) towards q_ref while
  // keeping the fingertip on the target. Returns the iterations spent; updates q and
  // residual.
  int PolishRedundant(const Eigen::Vector3d& p_WT_target, const FingerJointVector& q_ref,
                      FingerJointVector* q, double* residual);

  FingerJointVector lower_;
  FingerJointVector upper_;
  std::vector<FingerJointVector> restart_seeds_;
  Eigen::Vector3d p_WJ0_;  // world position of the first joint's origin (fixed)
  double max_reach_ = 0;   // upper bound on the tip's distance from it (m)
  FingerData data_;
  FingerJacobian J_;
};

class IpoptFingerIk;

/// The solver later callers use: FastFingerIk first, and IpoptFingerIk (created on first
/// need) when the fast backend does not succeed but comes within
/// `fallback_max_residual` of the target. Returns the Ipopt result if it succeeds,
/// otherwise the closer of the two results with the fast backend's status. A near miss
/// therefore costs both solves, and an Ipopt solve costs far more than a fast one
/// (docs/BENCHMARKS.md, "Finger IK"). Not thread-safe (Ipopt 3.11 + MUMPS is not,
/// DESIGN.md §5).
class CombinedFingerIk final : public FingerIkSolver {
 public:
  /// Throws InputError if `options` are invalid.
  CombinedFingerIk(const HandModel& hand, int finger, const FingerIkOptions& options = {});
  ~CombinedFingerIk() override;
  FingerIkResult Solve(const Eigen::Vector3d& p_WT_target,
                       const FingerJointVector& q_ref) override;

 private:
  FastFingerIk fast_;
  std::unique_ptr<IpoptFingerIk> ipopt_;
};

}  // namespace dexplan
