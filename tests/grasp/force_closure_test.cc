// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/force_closure.h"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/SVD>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/random.h"
#include "grasp/quality.h"
#include "tests/grasp/grasp_test_cases.h"

// Counting malloc (glibc symbol interposition): Eigen and operator new both allocate through
// malloc, so this sees every heap allocation of the code under test. Not with sanitizers,
// which interpose malloc themselves.
#if defined(__SANITIZE_ADDRESS__)
#define DEXPLAN_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DEXPLAN_COUNT_MALLOC 0
#endif
#endif
#ifndef DEXPLAN_COUNT_MALLOC
#define DEXPLAN_COUNT_MALLOC 1
#endif

#if DEXPLAN_COUNT_MALLOC
namespace {
std::atomic<bool> g_count_mallocs{false};
std::atomic<long> g_mallocs{0};
}  // namespace
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (g_count_mallocs.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(size);
}
#endif

namespace dexplan {
namespace {

using grasp_cases::Antipodal;
using grasp_cases::PointModel;
using grasp_cases::SoftModel;
using grasp_cases::RandomSphereGrasp;
using grasp_cases::Tetrahedron;
using grasp_cases::ThreeOnEquator;
using grasp_cases::UnitScale;

ForceClosureResult RunTest(const std::vector<PointContact>& contacts,
                        const ContactModelOptions& model) {
  ForceClosureWorkspace workspace;
  return TestForceClosure(contacts, model, UnitScale(), &workspace);
}

TEST(ForceClosureTest, ThreeContactsOnTheEquatorAreForceClosure) {
  const ForceClosureResult r = RunTest(ThreeOnEquator(), PointModel(0.8));
  EXPECT_EQ(r.status, SolverStatus::kSuccess);
  EXPECT_TRUE(r.force_closure);
  EXPECT_EQ(r.rank, 6);
  EXPECT_EQ(r.num_wrenches, 24);
  EXPECT_GT(r.d_star, 1e-3);
  EXPECT_LE(r.d_star, 1.0 / 24.0 + 1e-12);
}

// CriticalFriction's bisection against a plain scan of mu in steps of 0.001, and its bounds.
TEST(CriticalFrictionTest, MatchesAScanOfMuAndIsTheBoundaryOfForceClosure) {
  ForceClosureWorkspace workspace;
  for (const auto& [name, contacts] : {std::pair{"equator", ThreeOnEquator()},
                                       std::pair{"tetrahedron", Tetrahedron()}}) {
    SCOPED_TRACE(name);
    const ContactModelOptions model = PointModel(0.8);
    const double critical = CriticalFriction(contacts, model, UnitScale(), &workspace, 1e-6);
    double scanned = std::numeric_limits<double>::infinity();
    for (int k = 1; k <= 800; ++k) {
      if (RunTest(contacts, PointModel(k * 0.001)).force_closure) {
        scanned = k * 0.001;
        break;
      }
    }
    ASSERT_TRUE(std::isfinite(scanned));
    EXPECT_GT(critical, 0.0);
    EXPECT_LE(critical, scanned);
    EXPECT_GT(critical, scanned - 0.001 - 1e-6);
    EXPECT_TRUE(RunTest(contacts, PointModel(critical)).force_closure);
    EXPECT_FALSE(RunTest(contacts, PointModel(critical - 2e-6)).force_closure);
  }
  // Not force closure at the model's mu: infinite; frictionless closure needs none.
  EXPECT_EQ(CriticalFriction(Antipodal(), PointModel(0.8), UnitScale(), &workspace),
            std::numeric_limits<double>::infinity());
  ContactModelOptions frictionless;
  frictionless.type = ContactType::kFrictionless;
  EXPECT_EQ(CriticalFriction(Tetrahedron(), frictionless, UnitScale(), &workspace),
            std::numeric_limits<double>::infinity());
}

TEST(ForceClosureTest, TwoAntipodalPointContactsHaveRankFiveDespitePositiveMargin) {
  const ForceClosureResult r = RunTest(Antipodal(), PointModel(0.8));
  EXPECT_EQ(r.status, SolverStatus::kSuccess);
  EXPECT_FALSE(r.force_closure);
  EXPECT_EQ(r.rank, 5);  // no torque about the contact axis
  EXPECT_GT(r.d_star, 1e-3);
}

TEST(ForceClosureTest, TwoAntipodalSoftFingersAreForceClosure) {
  const ForceClosureResult r = RunTest(Antipodal(), SoftModel(0.8, 0.1));
  EXPECT_EQ(r.status, SolverStatus::kSuccess);
  EXPECT_TRUE(r.force_closure);
  EXPECT_EQ(r.rank, 6);
  EXPECT_EQ(r.num_wrenches, 32);
}

TEST(ForceClosureTest, TetrahedronWithMuHalfIsForceClosure) {
  const ForceClosureResult r = RunTest(Tetrahedron(), PointModel(0.5));
  EXPECT_TRUE(r.force_closure);
  EXPECT_EQ(r.rank, 6);
  // Frictionless tetrahedron: four forces through the centre, no torque at all.
  ContactModelOptions frictionless;
  frictionless.type = ContactType::kFrictionless;
  const ForceClosureResult f = RunTest(Tetrahedron(), frictionless);
  EXPECT_FALSE(f.force_closure);
  EXPECT_EQ(f.rank, 3);
}

TEST(ForceClosureTest, NoneOfTheTextbookCasesIsForceClosureWithoutFriction) {
  struct Case {
    std::vector<PointContact> contacts;
    ContactModelOptions model;
  };
  const std::vector<Case> cases = {{ThreeOnEquator(), PointModel(0.0)},
                                   {Antipodal(), PointModel(0.0)},
                                   {Antipodal(), SoftModel(0.0, 0.1)},
                                   {Tetrahedron(), PointModel(0.0)}};
  for (const Case& c : cases) {
    const ForceClosureResult r = RunTest(c.contacts, c.model);
    EXPECT_FALSE(r.force_closure) << c.contacts.size() << " " << ToString(c.model.type);
    EXPECT_LE(r.rank, 5);
    EXPECT_FALSE(std::isnan(r.d_star));
  }
  // Note: soft fingers with mu = 0 at the tetrahedron's vertices ARE force closure (four
  // normal forces positively span R^3 and their torsions span the torques); that is right.
  EXPECT_TRUE(RunTest(Tetrahedron(), SoftModel(0.0, 0.1)).force_closure);
}

TEST(ForceClosureTest, CoincidentContactsAreAnInfeasibleLpNotAHang) {
  const PointContact c = grasp_cases::SphereContact({0, 0, 1});
  const std::vector<PointContact> contacts(4, c);
  const ForceClosureResult r = RunTest(contacts, PointModel(0.8));
  EXPECT_FALSE(r.force_closure);
  EXPECT_EQ(r.status, SolverStatus::kInfeasible);  // all forces push along -z
  EXPECT_EQ(r.rank, 3);
  EXPECT_EQ(r.d_star, -std::numeric_limits<double>::infinity());
  // Two coincident pairs at antipodes: as two antipodal contacts.
  const std::vector<PointContact> pairs = {Antipodal()[0], Antipodal()[0], Antipodal()[1],
                                           Antipodal()[1]};
  const ForceClosureResult p = RunTest(pairs, PointModel(0.8));
  EXPECT_FALSE(p.force_closure);
  EXPECT_EQ(p.rank, 5);
}

TEST(ForceClosureTest, EmptyAndNonFiniteInputHaveDefinedVerdicts) {
  ForceClosureWorkspace workspace;
  const ForceClosureResult empty =
      TestForceClosure(std::vector<PointContact>{}, PointModel(0.8), UnitScale(), &workspace);
  EXPECT_FALSE(empty.force_closure);
  EXPECT_EQ(empty.status, SolverStatus::kInfeasible);
  WrenchMatrix W = GraspWrenchMatrix(ThreeOnEquator(), PointModel(0.8), UnitScale());
  W(2, 3) = std::numeric_limits<double>::quiet_NaN();
  const ForceClosureResult nan = TestForceClosure(W, &workspace);
  EXPECT_FALSE(nan.force_closure);
  EXPECT_EQ(nan.status, SolverStatus::kNumericalFailure);
}

TEST(ForceClosureTest, ZeroOrNonUnitNormalsAreInputErrorsAtTheBoundary) {
  std::vector<PointContact> contacts = ThreeOnEquator();
  contacts[1].n_O.setZero();
  try {
    GraspWrenchMatrix(contacts, PointModel(0.8), UnitScale(), "g.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("g.json: contacts[1].normal: expected a unit"));
  }
  contacts[1].n_O = Eigen::Vector3d(0, 2, 0);
  EXPECT_THROW(ValidateContacts(contacts, "x"), InputError);
  contacts[1].n_O = Eigen::Vector3d(0, 1, 0);
  contacts[2].p_OC.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ValidateContacts(contacts, "x"), InputError);
}

TEST(ForceClosureTest, MoreEdgesNeverLoseForceClosureOnTheTextbookCases) {
  // The 16-edge cone contains the 8-edge cone (its edges include the 8 edges).
  for (const auto& contacts : {ThreeOnEquator(), Tetrahedron()}) {
    const ForceClosureResult r8 = RunTest(contacts, PointModel(0.5, 8));
    const ForceClosureResult r16 = RunTest(contacts, PointModel(0.5, 16));
    // Both are force closure with 8 edges, so the implication is tested, not vacuous.
    ASSERT_TRUE(r8.force_closure) << contacts.size() << " contacts";
    EXPECT_TRUE(r16.force_closure) << contacts.size() << " contacts";
    EXPECT_EQ(r16.num_wrenches, 16 * static_cast<int>(contacts.size()));
  }
}

TEST(ForceClosureTest, WorkspaceReuseDoesNotAllocate) {
#if !DEXPLAN_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting is off under sanitizers";
#else
  RandomGenerator rng(11);
  std::vector<std::vector<PointContact>> grasps;
  for (int i = 0; i < 50; ++i) grasps.push_back(RandomSphereGrasp(&rng, 3 + i % 3, 0.5));
  ForceClosureWorkspace workspace(5 * 16);
  const ContactModelOptions model = PointModel(0.8);
  TestForceClosure(grasps[0], model, UnitScale(), &workspace);  // warm
  int force_closure = 0;
  g_mallocs = 0;
  g_count_mallocs = true;
  for (const auto& grasp : grasps) {
    force_closure += TestForceClosure(grasp, model, UnitScale(), &workspace).force_closure;
  }
  g_count_mallocs = false;
  EXPECT_EQ(g_mallocs.load(), 0);
  EXPECT_GT(force_closure, 0);
  // A larger grasp than the workspace was sized for grows it (and is still correct).
  ForceClosureWorkspace small(4);
  EXPECT_TRUE(TestForceClosure(ThreeOnEquator(), model, UnitScale(), &small).force_closure);
  EXPECT_GE(small.max_wrenches(), 24);
#endif
}

// ---- Cross-check against independent computations of the same verdict ----

// The same LP, max d s.t. W λ = 0, 1'λ = 1, λ_i - d >= 0, as an Ipopt NLP (interior point,
// nothing shared with the simplex). Variables x = [λ (N); d].
class ForceClosureNlp : public Ipopt::TNLP {
 public:
  explicit ForceClosureNlp(const WrenchMatrix& W) : W_(W), n_(static_cast<int>(W.cols())) {}
  double d_star() const { return d_star_; }
  bool solved() const { return solved_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac,
                    Ipopt::Index& nnz_h, IndexStyleEnum& style) override {
    n = n_ + 1;
    m = 7 + n_;
    nnz_jac = 6 * n_ + n_ + 2 * n_;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (int i = 0; i < n - 1; ++i) {
      x_l[i] = -1e19;
      x_u[i] = 1e19;
    }
    x_l[n - 1] = -1.0;  // d* < -1 or d* = -1 both mean "not force closure"
    x_u[n - 1] = 1.0;
    for (int r = 0; r < 6; ++r) g_l[r] = g_u[r] = 0.0;
    g_l[6] = g_u[6] = 1.0;
    for (int r = 7; r < m; ++r) {
      g_l[r] = 0.0;
      g_u[r] = 1e19;
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    for (int i = 0; i < n - 1; ++i) x[i] = 1.0 / n_;
    x[n - 1] = 0.0;
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = -x[n - 1];
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number* g) override {
    for (int i = 0; i < n; ++i) g[i] = 0.0;
    g[n - 1] = -1.0;
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    for (int r = 0; r < 6; ++r) {
      g[r] = 0.0;
      for (int i = 0; i < n_; ++i) g[r] += W_(r, i) * x[i];
    }
    g[6] = 0.0;
    for (int i = 0; i < n_; ++i) g[6] += x[i];
    for (int i = 0; i < n_; ++i) g[7 + i] = x[i] - x[n_];
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    int k = 0;
    for (int r = 0; r < 6; ++r) {
      for (int i = 0; i < n_; ++i, ++k) {
        if (values == nullptr) {
          rows[k] = r;
          cols[k] = i;
        } else {
          values[k] = W_(r, i);
        }
      }
    }
    for (int i = 0; i < n_; ++i, ++k) {
      if (values == nullptr) {
        rows[k] = 6;
        cols[k] = i;
      } else {
        values[k] = 1.0;
      }
    }
    for (int i = 0; i < n_; ++i) {
      if (values == nullptr) {
        rows[k] = 7 + i;
        cols[k] = i;
        rows[k + 1] = 7 + i;
        cols[k + 1] = n_;
      } else {
        values[k] = 1.0;
        values[k + 1] = -1.0;
      }
      k += 2;
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index*, Ipopt::Index*,
              Ipopt::Number*) override {
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solved_ = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    d_star_ = x[n - 1];
  }

 private:
  WrenchMatrix W_;
  int n_;
  double d_star_ = 0.0;
  bool solved_ = false;
};

TEST(ForceClosureTest, AgreesWithIpoptAndWithTheConvexHullOnRandomGrasps) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetIntegerValue("max_iter", 500);
  ASSERT_EQ(app->Initialize(), Ipopt::Solve_Succeeded);

  constexpr double kTolerance = 1e-6;  // |d*| below this is "on the boundary": not compared
  RandomGenerator rng(2024);
  ForceClosureWorkspace workspace;
  int compared = 0, force_closure = 0, not_force_closure = 0, boundary = 0;
  for (int trial = 0; trial < 1200; ++trial) {
    const int k = 3 + trial % 3;
    const ContactModelOptions model = PointModel(rng.Uniform(0.0, 1.0), trial % 4 == 0 ? 4 : 8);
    const std::vector<PointContact> contacts = RandomSphereGrasp(&rng, k, 0.7);
    const WrenchMatrix W = GraspWrenchMatrix(contacts, model, UnitScale());
    const ForceClosureResult ours = TestForceClosure(W, &workspace);
    ASSERT_TRUE(ours.status == SolverStatus::kSuccess || ours.status == SolverStatus::kInfeasible)
        << trial;
    if (std::abs(ours.d_star) < kTolerance) {
      ++boundary;
      continue;
    }
    ++compared;
    (ours.force_closure ? force_closure : not_force_closure) += 1;

    // Ipopt's d*, and an SVD rank.
    Ipopt::SmartPtr<ForceClosureNlp> nlp = new ForceClosureNlp(W);
    app->OptimizeTNLP(nlp);
    const int svd_rank = static_cast<int>(Eigen::JacobiSVD<Eigen::MatrixXd>(W).rank());
    const bool ipopt_force_closure = nlp->solved() && nlp->d_star() > kTolerance && svd_rank == 6;
    EXPECT_EQ(ours.force_closure, ipopt_force_closure)
        << "trial " << trial << " d* " << ours.d_star << " ipopt " << nlp->d_star();
    if (ours.status == SolverStatus::kSuccess && ours.d_star > -1.0 && nlp->solved()) {
      EXPECT_NEAR(ours.d_star, nlp->d_star(), 1e-6) << "trial " << trial;
    }
    EXPECT_EQ(ours.rank, svd_rank) << "trial " << trial;

    // The hull: force closure iff the origin is strictly inside conv{w} (qhull fails on a
    // flat hull, i.e. rank < 6).
    const HullSummary hull = ComputeHull(W, false);
    const bool hull_force_closure =
        hull.status == SolverStatus::kSuccess && hull.min_facet_distance > 1e-9;
    EXPECT_EQ(ours.force_closure, hull_force_closure)
        << "trial " << trial << " d* " << ours.d_star << " hull " << hull.min_facet_distance;
  }
  EXPECT_GE(compared, 1000);
  EXPECT_GT(force_closure, 200);
  EXPECT_GT(not_force_closure, 200);
  RecordProperty("force_closure", force_closure);
  RecordProperty("not_force_closure", not_force_closure);
  RecordProperty("boundary", boundary);
}

}  // namespace
}  // namespace dexplan
