// SPDX-License-Identifier: BSD-3-Clause
// TestForceClosure() (ForceClosureLp, the 6-row simplex, and the outer-product Gram rank)
// against TestForceClosureReference() (DenseLpSolver and the lazy-product Gram rank, the
// implementation it replaced) on many random and degenerate grasps: the same verdict, rank,
// status and pivot count, and d* equal to the last bit.
#include "grasp/force_closure_lp.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/random.h"
#include "grasp/force_closure.h"
#include "solvers/dense_lp.h"
#include "tests/grasp/grasp_test_cases.h"

namespace dexplan {
namespace {

using grasp_cases::Antipodal;
using grasp_cases::PointModel;
using grasp_cases::RandomSphereGrasp;
using grasp_cases::SoftModel;
using grasp_cases::SphereContact;
using grasp_cases::UnitScale;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// Counts what was compared, so that a test that compares nothing fails.
struct Tally {
  int compared = 0;
  int force_closure = 0;
  int rank_deficient = 0;
  int infeasible = 0;
  int near_zero = 0;  // |d*| < 1e-9: the verdict's borderline
};

void ExpectSame(const ForceClosureResult& fast, const ForceClosureResult& ref,
                const std::string& what, Tally* tally) {
  EXPECT_EQ(fast.status, ref.status) << what;
  EXPECT_EQ(fast.force_closure, ref.force_closure) << what;
  EXPECT_EQ(fast.rank, ref.rank) << what;
  EXPECT_EQ(fast.num_wrenches, ref.num_wrenches) << what;
  EXPECT_EQ(fast.lp_iterations, ref.lp_iterations) << what;
  EXPECT_TRUE(SameBits(fast.d_star, ref.d_star))
      << what << fmt::format(": d* {:.17g} vs reference {:.17g}", fast.d_star, ref.d_star);
  ++tally->compared;
  tally->force_closure += ref.force_closure ? 1 : 0;
  tally->rank_deficient += ref.rank < 6 ? 1 : 0;
  tally->infeasible += ref.status == SolverStatus::kInfeasible ? 1 : 0;
  tally->near_zero += std::abs(ref.d_star) < 1e-9 ? 1 : 0;
}

void Compare(const std::vector<PointContact>& contacts, const ContactModelOptions& model,
             const WrenchScale& scale, ForceClosureWorkspace* workspace, const std::string& what,
             Tally* tally) {
  const ForceClosureResult fast = TestForceClosure(contacts, model, scale, workspace);
  const ForceClosureResult ref = TestForceClosureReference(contacts, model, scale, workspace);
  ExpectSame(fast, ref, what, tally);
}

ContactModelOptions RandomModel(RandomGenerator* rng, int trial) {
  ContactModelOptions model;
  switch (trial % 5) {
    case 0:
      model = SoftModel(rng->Uniform(0.0, 1.0), rng->Uniform(0.0, 0.2));
      break;
    case 1:
      model.type = ContactType::kFrictionless;
      break;
    default:
      model = PointModel(rng->Uniform(0.0, 1.2), 3 + static_cast<int>(rng->Uniform(0.0, 14.0)));
      break;
  }
  if (trial % 7 == 0) model.mu = 0.0;
  if (trial % 3 == 0) model.cone_phase = rng->Uniform(-3.0, 3.0);
  return model;
}

TEST(ForceClosureLpTest, MatchesTheReferenceOnRandomGraspsBitForBit) {
  RandomGenerator rng(7);
  ForceClosureWorkspace workspace(8);  // grows during the test: Reserve() is exercised too
  Tally tally;
  for (int trial = 0; trial < 4000; ++trial) {
    const int k = 1 + trial % 6;
    const ContactModelOptions model = RandomModel(&rng, trial);
    std::vector<PointContact> contacts = RandomSphereGrasp(&rng, k, rng.Uniform(0.0, 1.2));
    WrenchScale scale;
    scale.p_OR = Eigen::Vector3d(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3), 0.0);
    scale.rho = rng.Uniform(0.3, 3.0);
    Compare(contacts, model, scale, &workspace, fmt::format("trial {}", trial), &tally);
  }
  EXPECT_EQ(tally.compared, 4000);
  EXPECT_GT(tally.force_closure, 500);
  EXPECT_GT(tally.rank_deficient, 500);
}

TEST(ForceClosureLpTest, MatchesTheReferenceOnDegenerateGrasps) {
  RandomGenerator rng(8);
  ForceClosureWorkspace workspace;
  Tally tally;
  for (int trial = 0; trial < 600; ++trial) {
    const ContactModelOptions model = RandomModel(&rng, trial);
    std::vector<PointContact> base = RandomSphereGrasp(&rng, 2 + trial % 3, 0.5);
    // Coincident contacts: a contact repeated (once, or the whole grasp at one point).
    std::vector<PointContact> repeated = base;
    repeated.push_back(base[0]);
    Compare(repeated, model, UnitScale(), &workspace, fmt::format("repeated {}", trial), &tally);
    Compare(std::vector<PointContact>(4, base[0]), model, UnitScale(), &workspace,
            fmt::format("coincident {}", trial), &tally);
    // Antipodal pairs (rank 5 for point contacts), on random axes, and doubled.
    const Eigen::Vector3d axis = rng.UnitVector();
    const std::vector<PointContact> antipodal = {SphereContact(axis), SphereContact(-axis)};
    Compare(antipodal, model, UnitScale(), &workspace, fmt::format("antipodal {}", trial),
            &tally);
    const std::vector<PointContact> doubled = {antipodal[0], antipodal[0], antipodal[1],
                                               antipodal[1]};
    Compare(doubled, model, UnitScale(), &workspace, fmt::format("doubled {}", trial), &tally);
    // Contacts in one plane through the centre (a textbook rank drop), with friction.
    std::vector<PointContact> planar;
    for (int i = 0; i < 4; ++i) {
      const double a = rng.Uniform(0.0, 6.3);
      planar.push_back(SphereContact({std::cos(a), std::sin(a), 0.0}));
    }
    Compare(planar, model, UnitScale(), &workspace, fmt::format("planar {}", trial), &tally);
  }
  // The textbook cases, mu = 0 and the frictionless model included.
  for (const double mu : {0.0, 1e-12, 1e-3, 0.5, 0.8}) {
    for (const auto& contacts : {grasp_cases::ThreeOnEquator(), grasp_cases::Tetrahedron(),
                                 Antipodal()}) {
      Compare(contacts, PointModel(mu), UnitScale(), &workspace, "textbook", &tally);
      Compare(contacts, SoftModel(mu, 0.1), UnitScale(), &workspace, "textbook soft", &tally);
    }
  }
  EXPECT_EQ(tally.compared, 600 * 5 + 30);
  EXPECT_GT(tally.infeasible, 100);
  EXPECT_GT(tally.rank_deficient, 1000);
}

// Grasps at the force-closure boundary: at the critical friction coefficient and a few
// ulps-to-1e-6 around it, where d* is about 0 and the verdict turns.
TEST(ForceClosureLpTest, MatchesTheReferenceAtTheForceClosureBoundary) {
  RandomGenerator rng(9);
  ForceClosureWorkspace workspace;
  Tally tally;
  int boundaries = 0;
  for (int trial = 0; trial < 400 && boundaries < 60; ++trial) {
    const std::vector<PointContact> contacts = RandomSphereGrasp(&rng, 3 + trial % 3, 0.9);
    const ContactModelOptions model = PointModel(1.5, trial % 2 == 0 ? 8 : 5);
    const double critical = CriticalFriction(contacts, model, UnitScale(), &workspace, 1e-12);
    if (!(critical > 0.0) || !std::isfinite(critical)) continue;
    ++boundaries;
    for (const double delta : {-1e-6, -1e-9, -1e-11, 0.0, 1e-11, 1e-9, 1e-6}) {
      ContactModelOptions m = model;
      m.mu = critical + delta;
      Compare(contacts, m, UnitScale(), &workspace,
              fmt::format("trial {} mu* {:.17g} + {}", trial, critical, delta), &tally);
    }
  }
  EXPECT_GE(boundaries, 60);
  EXPECT_GT(tally.near_zero, 100);
  EXPECT_GT(tally.force_closure, 60);
}

// Wrench matrices that no grasp gives: Gaussian, low-rank, scaled by 1e-8 and 1e8, with
// zero and repeated columns, and every N from 1 to 40 (both parities of N + 1, which the
// phase-1 reduced costs depend on).
TEST(ForceClosureLpTest, MatchesTheReferenceOnArbitraryWrenchMatrices) {
  RandomGenerator rng(10);
  ForceClosureWorkspace workspace;
  Tally tally;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % 40;
    WrenchMatrix W(6, n);
    const int rank = 1 + (trial / 40) % 6;
    Eigen::MatrixXd B(6, rank), C(rank, n);
    for (int i = 0; i < B.size(); ++i) B.data()[i] = rng.Normal();
    for (int i = 0; i < C.size(); ++i) C.data()[i] = rng.Normal();
    W = B * C;
    if (trial % 5 == 1) W *= 1e-8;
    if (trial % 5 == 2) W *= 1e8;
    if (trial % 7 == 3) W.col(0).setZero();
    if (trial % 11 == 4 && n > 2) W.col(n - 1) = W.col(1);
    // Shift the mean so that some problems are infeasible and some not.
    if (trial % 3 == 0) W.colwise() += W.rowwise().mean() * rng.Uniform(-1.0, 1.0);
    const ForceClosureResult fast = TestForceClosure(W, &workspace);
    const ForceClosureResult ref = TestForceClosureReference(W, &workspace);
    ExpectSame(fast, ref, fmt::format("trial {} n {} rank {}", trial, n, rank), &tally);
  }
  EXPECT_EQ(tally.compared, 2000);
  EXPECT_GT(tally.infeasible, 100);
  EXPECT_GT(tally.rank_deficient, 1000);
}

// The non-finite and overflowing inputs of DenseLpSolver's kNumericalFailure.
TEST(ForceClosureLpTest, MatchesTheReferenceOnNonFiniteAndHugeInput) {
  ForceClosureWorkspace workspace;
  Tally tally;
  WrenchMatrix W = GraspWrenchMatrix(grasp_cases::ThreeOnEquator(), PointModel(0.8), UnitScale());
  W(2, 3) = std::numeric_limits<double>::infinity();
  ExpectSame(TestForceClosure(W, &workspace), TestForceClosureReference(W, &workspace), "inf",
             &tally);
  W(2, 3) = 1.7e308;  // the mean is finite, W - mean overflows
  W(2, 4) = -1.7e308;
  ExpectSame(TestForceClosure(W, &workspace), TestForceClosureReference(W, &workspace), "huge",
             &tally);
  EXPECT_EQ(TestForceClosure(W, &workspace).status, SolverStatus::kNumericalFailure);
  EXPECT_EQ(tally.compared, 2);
}

// ForceClosureLp on its own against DenseLpSolver on A = W - mean, b = -mean, c = 1: the
// fields TestForceClosure() does not pass on (redundant rows, unboundedness) too, and a
// pivot limit small enough to be hit.
TEST(ForceClosureLpTest, SolveMatchesDenseLpSolver) {
  RandomGenerator rng(12);
  int redundant = 0, limited = 0;
  for (int trial = 0; trial < 600; ++trial) {
    DenseLpOptions options;
    if (trial % 10 == 0) options.max_iterations = 1 + trial % 7;
    if (trial % 10 == 1) options.degenerate_pivots_before_bland = 0;
    const ContactModelOptions model = RandomModel(&rng, trial);
    std::vector<PointContact> contacts = RandomSphereGrasp(&rng, 2 + trial % 4, 0.8);
    if (trial % 4 == 0) contacts.push_back(contacts[0]);
    const WrenchMatrix W = GraspWrenchMatrix(contacts, model, UnitScale());
    const int n = static_cast<int>(W.cols());
    const Eigen::Matrix<double, 6, 1> mean = W.rowwise().mean();
    ForceClosureLp fast(n, options);
    DenseLpSolver general(6, n, options);
    const DenseLpResult a = fast.Solve(W, mean);
    const Eigen::MatrixXd A = W.colwise() - mean;
    const Eigen::VectorXd b = -mean;
    const Eigen::VectorXd c = Eigen::VectorXd::Ones(n);
    const DenseLpResult r = general.Solve(A, b, c);
    const std::string what = fmt::format("trial {}", trial);
    EXPECT_EQ(a.status, r.status) << what;
    EXPECT_EQ(a.unbounded, r.unbounded) << what;
    EXPECT_EQ(a.iterations, r.iterations) << what;
    EXPECT_EQ(a.redundant_rows, r.redundant_rows) << what;
    EXPECT_TRUE(SameBits(a.objective, r.objective)) << what;
    redundant += r.redundant_rows > 0 ? 1 : 0;
    limited += r.status == SolverStatus::kMaxIterations ? 1 : 0;
  }
  EXPECT_GT(redundant, 50);
  EXPECT_GT(limited, 20);
}

}  // namespace
}  // namespace dexplan
