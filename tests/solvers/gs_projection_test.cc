// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/gs_projection.h"

#include <cmath>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/random.h"
#include "core/se3.h"
#include "solvers/finger_ik.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::SeedProblem;
using test::InputErrorMessage;

using ::testing::HasSubstr;

// A surface point whose direction from the reference point is `p_OS`'s turned by an angle
// of up to `max_angle` about a random axis (radial cast, so it is on the mesh).
SurfacePoint PerturbRadially(const ObjectModel& object, const SurfacePoint& point,
                             double max_angle, RandomGenerator* rng) {
  const Eigen::Vector3d d = point.p_OS - object.reference_point();
  const Eigen::AngleAxisd turn(rng->Uniform(0.0, max_angle), rng->UnitVector());
  return *object.RadialRayCast(turn * d);
}

GsSample PerturbedSample(const Problem& problem, const std::vector<int>& fingers,
                         double max_translation, double max_angle, double max_contact_angle,
                         RandomGenerator* rng) {
  GsSample sample;
  sample.X_WO = RandomPoseNear(problem.X_WO_start, max_translation, max_angle, rng);
  for (int finger : fingers) {
    Contact contact = *problem.start_grasp.Find(finger);
    contact.point = PerturbRadially(problem.object, contact.point, max_contact_angle, rng);
    sample.grasp.contacts.push_back(contact);
  }
  return sample;
}

// Checks the facts a projected configuration must satisfy (GoogleTest failures on a violation).
void ExpectValidConfiguration(const Problem& problem, const GsSample& sample,
                              const GsProjectionResult& result) {
  const HandModel& hand = problem.hand;
  ASSERT_EQ(result.grasp.contacts.size(), sample.grasp.contacts.size());
  ASSERT_EQ(result.q.size(), sample.grasp.contacts.size());
  const Eigen::Matrix3d R = result.X_WO.linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  for (std::size_t j = 0; j < result.grasp.contacts.size(); ++j) {
    const Contact& contact = result.grasp.contacts[j];
    EXPECT_EQ(contact.finger, sample.grasp.contacts[j].finger);
    EXPECT_TRUE(hand.WithinLimits(contact.finger, result.q[j]));
    // Fingertip on the contact point in world coordinates; a round tip's centre is one
    // radius out along the contact normal, and its sphere touches the object there: the
    // centre is one radius from the surface, and the contact is its closest point.
    const double r = hand.finger(contact.finger).tip_radius;
    const Eigen::Vector3d p_WT = FingertipPosition(hand, contact.finger, result.q[j]);
    EXPECT_LT((p_WT - result.X_WO * (contact.point.p_OS + r * contact.point.n_O)).norm(), 1e-6);
    const ClosestPoint closest = problem.object.FindClosestPoint(result.X_WO.inverse() * p_WT);
    EXPECT_NEAR(closest.distance, r, 1e-6);
    EXPECT_LT((closest.point.p_OS - contact.point.p_OS).norm(), 1e-5);
    // Contact on the surface, with its face's normal.
    EXPECT_LT(problem.object.FindClosestPoint(contact.point.p_OS).distance, 1e-9);
    ASSERT_GE(contact.point.face, 0);
    EXPECT_LT((contact.point.n_O - problem.object.face_normal(contact.point.face)).norm(), 1e-12);
  }
}

// Distance of a configuration (pose, contacts) to a sample as GsProjectionNlp measures it
// with the radial chart: |u| = tan(angle between the sampled and the actual direction).
double RadialDistanceToSample(const ObjectModel& object, const GsSample& sample,
                              const Eigen::Isometry3d& X_WO, const Grasp& grasp,
                              const GsProjectionOptions& options) {
  const double rho = object.rho();
  double f = options.translation_weight / (rho * rho) *
             (X_WO.translation() - sample.X_WO.translation()).squaredNorm();
  const Eigen::Quaterniond qs(sample.X_WO.linear());
  Eigen::Quaterniond q(X_WO.linear());
  if (q.coeffs().dot(qs.coeffs()) < 0) q.coeffs() *= -1.0;
  f += 4.0 * options.rotation_weight * (q.coeffs() - qs.coeffs()).squaredNorm();
  for (std::size_t j = 0; j < grasp.contacts.size(); ++j) {
    const Eigen::Vector3d a = sample.grasp.contacts[j].point.p_OS - object.reference_point();
    const Eigen::Vector3d b = grasp.contacts[j].point.p_OS - object.reference_point();
    const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
    f += options.contact_weight * std::pow(std::tan(angle), 2);
  }
  return f;
}

TEST(GsProjectionOptionsTest, ValidateNamesTheBadField) {
  EXPECT_NO_THROW(GsProjectionOptions{}.Validate());
  GsProjectionOptions options;
  options.rotation_weight = 0.0;
  EXPECT_THAT(InputErrorMessage([&] { options.Validate(); }), HasSubstr("rotation_weight"));
  options = {};
  options.joint_weight = -1.0;
  EXPECT_THAT(InputErrorMessage([&] { options.Validate(); }), HasSubstr("joint_weight"));
  options = {};
  options.radial_chart_radius = 0.0;
  EXPECT_THAT(InputErrorMessage([&] { options.Validate(); }), HasSubstr("radial_chart_radius"));
  options = {};
  options.max_iterations = 0;
  EXPECT_THAT(InputErrorMessage([&] { options.Validate(); }), HasSubstr("max_iterations"));
}

TEST(GsProjectionNlpTest, MalformedSamplesAreInputErrors) {
  const Problem problem = SeedProblem("sphere_reorientation");
  GsSample sample{problem.X_WO_start, {}};
  EXPECT_THAT(InputErrorMessage([&] { GsProjectionNlp(problem.hand, problem.object, sample, {}); }),
              HasSubstr("at least one contact"));
  sample.grasp = problem.start_grasp;
  std::swap(sample.grasp.contacts[0], sample.grasp.contacts[1]);
  EXPECT_THAT(InputErrorMessage([&] { GsProjectionNlp(problem.hand, problem.object, sample, {}); }),
              HasSubstr("sorted and unique"));
  sample.grasp = problem.start_grasp;
  sample.grasp.contacts[2].finger = 7;
  EXPECT_THAT(InputErrorMessage([&] { GsProjectionNlp(problem.hand, problem.object, sample, {}); }),
              HasSubstr("finger 7"));
}

// The seed's sphere and box tasks with the round-tipped seed hand.
constexpr const char* kRoundTipSphere =
    DEXPLAN_SOURCE_DIR "/tests/data/problems/sphere_reorientation_round_tips.yaml";
constexpr const char* kRoundTipBox =
    DEXPLAN_SOURCE_DIR "/tests/data/problems/box_reorientation_round_tips.yaml";

// The seed's sphere task with coupled joints (four_finger_coupled.yaml).
constexpr const char* kCoupledSphere =
    DEXPLAN_SOURCE_DIR "/tests/data/problems/sphere_reorientation_coupled.yaml";

struct DerivativeCase {
  const char* problem;
  SurfaceChart chart;
};

void PrintTo(const DerivativeCase& c, std::ostream* os) {
  *os << c.problem << (c.chart == SurfaceChart::kRadial ? " radial" : " tangent-plane");
}

class GsProjectionNlpDerivativesTest : public ::testing::TestWithParam<DerivativeCase> {};

// Gradient, Jacobian and Lagrangian Hessian against central differences at random points
// near the sample, and every nonzero inside the declared sparsity structure.
TEST_P(GsProjectionNlpDerivativesTest, MatchCentralDifferences) {
  const std::string name = GetParam().problem;
  const Problem problem = name.find('/') == std::string::npos ? SeedProblem(name)
                                                              : LoadProblem(name);
  GsProjectionOptions options;
  options.chart = GetParam().chart;
  RandomGenerator rng(6001);
  for (int trial = 0; trial < 8; ++trial) {
    const GsSample sample = PerturbedSample(problem, {0, 1, 2, 3}, 0.01, 0.3, 0.2, &rng);
    GsProjectionNlp nlp(problem.hand, problem.object, sample, options);
    const int n = nlp.num_variables(), m = nlp.num_constraints();
    std::vector<FingerJointVector> q;
    for (const Contact& c : sample.grasp.contacts) {
      FingerJointVector qc = problem.hand.MidConfiguration(c.finger);
      for (int k = 0; k < qc.size(); ++k) qc[k] += rng.Uniform(-0.3, 0.3);
      q.push_back(qc);
    }
    Eigen::VectorXd x = nlp.SamplePoint(q);
    x.head<3>() += 0.003 * rng.UnitVector();
    x.segment<4>(3) +=
        0.05 * Eigen::Vector4d(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
    const double u_scale = nlp.chart() == SurfaceChart::kRadial ? 0.1 : 0.002;
    for (int j = 0; j < nlp.num_contacts(); ++j) {
      x[nlp.contact_offset(j)] += rng.Uniform(-u_scale, u_scale);
      x[nlp.contact_offset(j) + 1] += rng.Uniform(-u_scale, u_scale);
    }
    const double sigma = rng.Uniform(0.5, 2.0);
    Eigen::VectorXd lambda(m);
    for (int c = 0; c < m; ++c) lambda[c] = rng.Normal();

    Eigen::VectorXd gradient, g;
    Eigen::MatrixXd J, H;
    ASSERT_TRUE(nlp.ObjectiveGradient(x, &gradient));
    ASSERT_TRUE(nlp.ConstraintJacobian(x, &J));
    ASSERT_TRUE(nlp.LagrangianHessian(x, sigma, lambda, &H));
    EXPECT_LT((H - H.transpose()).norm(), 1e-12);

    const double h = 1e-7;
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      double fp = 0, fm = 0;
      ASSERT_TRUE(nlp.Objective(xp, &fp));
      ASSERT_TRUE(nlp.Objective(xm, &fm));
      EXPECT_NEAR(gradient[k], (fp - fm) / (2 * h), 1e-5 * (1 + std::abs(gradient[k])));
      Eigen::VectorXd gp, gm;
      ASSERT_TRUE(nlp.Constraints(xp, &gp));
      ASSERT_TRUE(nlp.Constraints(xm, &gm));
      EXPECT_LT((J.col(k) - (gp - gm) / (2 * h)).norm(), 1e-6) << "Jacobian column " << k;
      Eigen::VectorXd grad_p, grad_m;
      Eigen::MatrixXd Jp, Jm;
      ASSERT_TRUE(nlp.ObjectiveGradient(xp, &grad_p));
      ASSERT_TRUE(nlp.ObjectiveGradient(xm, &grad_m));
      ASSERT_TRUE(nlp.ConstraintJacobian(xp, &Jp));
      ASSERT_TRUE(nlp.ConstraintJacobian(xm, &Jm));
      const Eigen::VectorXd column =
          (sigma * (grad_p - grad_m) + (Jp - Jm).transpose() * lambda) / (2 * h);
      EXPECT_LT((H.col(k) - column).norm(), 1e-4 * (1 + H.col(k).norm())) << "Hessian column " << k;
    }
    // Sparsity: zero every declared entry; nothing may remain.
    Eigen::MatrixXd J_rest = J, H_rest = H.triangularView<Eigen::Lower>();
    for (const auto& [r, c] : nlp.JacobianStructure()) J_rest(r, c) = 0.0;
    for (const auto& [r, c] : nlp.HessianStructure()) {
      ASSERT_GE(r, c);
      H_rest(r, c) = 0.0;
    }
    EXPECT_EQ(J_rest.norm(), 0.0);
    EXPECT_EQ(H_rest.norm(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Charts, GsProjectionNlpDerivativesTest,
    ::testing::Values(DerivativeCase{"sphere_reorientation", SurfaceChart::kRadial},
                      DerivativeCase{"box_reorientation", SurfaceChart::kRadial},
                      DerivativeCase{"sphere_reorientation", SurfaceChart::kTangentPlane},
                      DerivativeCase{"box_reorientation", SurfaceChart::kTangentPlane},
                      DerivativeCase{kRoundTipSphere, SurfaceChart::kRadial},
                      DerivativeCase{kRoundTipBox, SurfaceChart::kTangentPlane},
                      DerivativeCase{kCoupledSphere, SurfaceChart::kRadial}));

// Round fingertips (8 mm spheres), Ipopt and Newton: every result puts each tip sphere on
// its contact (ExpectValidConfiguration), and most samples project.
TEST(GsProjectorTest, ProjectsWithRoundFingertips) {
  for (const char* file : {kRoundTipSphere, kRoundTipBox}) {
    const Problem problem = LoadProblem(file);
    for (ProjectionMethod method : {ProjectionMethod::kIpopt, ProjectionMethod::kNewton}) {
      GsProjectionOptions options;
      options.return_feasible_samples = false;
      options.method = method;
      GsProjector projector(problem.hand, problem.object, options);
      RandomGenerator rng(6012);
      int successes = 0;
      const int trials = 10;
      for (int i = 0; i < trials; ++i) {
        const GsSample sample = PerturbedSample(problem, {0, 1, 2, 3}, 0.01, 0.3, 0.2, &rng);
        const GsProjectionResult result = projector.Project(sample);
        if (result.status != SolverStatus::kSuccess) continue;
        ++successes;
        ExpectValidConfiguration(problem, sample, result);
      }
      EXPECT_GE(successes, trials - 2) << file;
    }
  }
}

// Random samples near the sphere's start configuration, for I = all four fingers and for
// every three-finger subset: each successful result satisfies the GS constraints, and most
// samples succeed.
TEST(GsProjectorTest, ProjectsOntoGs4AndGs3) {
  const Problem problem = SeedProblem("sphere_reorientation");
  GsProjectionOptions options;
  options.return_feasible_samples = false;  // exercise Ipopt on every sample
  GsProjector projector(problem.hand, problem.object, options);
  RandomGenerator rng(6002);
  const std::vector<std::vector<int>> subsets = {
      {0, 1, 2, 3}, {1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (const std::vector<int>& fingers : subsets) {
    int successes = 0;
    const int trials = 8;
    for (int i = 0; i < trials; ++i) {
      const GsSample sample = PerturbedSample(problem, fingers, 0.015, 0.4, 0.3, &rng);
      const GsProjectionResult result = projector.Project(sample);
      if (result.status != SolverStatus::kSuccess) continue;
      ++successes;
      EXPECT_LE(result.residual, projector.options().tolerance);
      EXPECT_GT(result.iterations, 0);
      ExpectValidConfiguration(problem, sample, result);
    }
    EXPECT_GE(successes, trials - 1) << "subset of size " << fingers.size();
  }
}

TEST(GsProjectorTest, SameSampleGivesTheSameResult) {
  const Problem problem = SeedProblem("sphere_reorientation");
  RandomGenerator rng_a(6003), rng_b(6003);
  const GsSample a = PerturbedSample(problem, {0, 1, 2, 3}, 0.02, 0.5, 0.3, &rng_a);
  const GsSample b = PerturbedSample(problem, {0, 1, 2, 3}, 0.02, 0.5, 0.3, &rng_b);
  GsProjector first(problem.hand, problem.object);
  GsProjector second(problem.hand, problem.object);
  const GsProjectionResult r1 = first.Project(a);
  const GsProjectionResult r2 = first.Project(b);  // same projector, repeated
  const GsProjectionResult r3 = second.Project(b);  // fresh projector
  for (const GsProjectionResult* r : {&r2, &r3}) {
    EXPECT_EQ(r->status, r1.status);
    EXPECT_EQ(r->iterations, r1.iterations);
    EXPECT_EQ(r->X_WO.matrix(), r1.X_WO.matrix());
    for (std::size_t j = 0; j < r1.q.size(); ++j) {
      EXPECT_EQ(r->q[j], r1.q[j]);
      EXPECT_EQ(r->grasp.contacts[j].point.p_OS, r1.grasp.contacts[j].point.p_OS);
    }
  }
}

// The seed problems' start configurations are in GS_4. From a slightly perturbed sample the
// projection returns a configuration at least as close to the sample as the start is (the
// start is feasible, so the local optimum near it can only be closer), hence nearby.
TEST(GsProjectorTest, PerturbedStartConfigurationsProjectNearby) {
  for (const char* name : {"sphere_reorientation", "box_reorientation", "pencil_inverting"}) {
    SCOPED_TRACE(name);
    const Problem problem = SeedProblem(name);
    ASSERT_TRUE(problem.object.is_star_shaped());
    GsProjectionOptions options;
    options.joint_weight = 0.0;  // 3-joint fingers: the joints follow from the contacts
    options.return_feasible_samples = false;
    GsProjector projector(problem.hand, problem.object, options);
    RandomGenerator rng(6004);
    for (int i = 0; i < 4; ++i) {
      const GsSample sample = PerturbedSample(problem, {0, 1, 2, 3}, 0.002, 0.03, 0.03, &rng);
      const GsProjectionResult result = projector.Project(sample);
      ASSERT_EQ(result.status, SolverStatus::kSuccess) << i;
      ExpectValidConfiguration(problem, sample, result);
      const double start_distance = RadialDistanceToSample(
          problem.object, sample, problem.X_WO_start, problem.start_grasp, options);
      EXPECT_LE(result.distance, start_distance + 1e-9) << i;
      EXPECT_NEAR(result.distance,
                  RadialDistanceToSample(problem.object, sample, result.X_WO, result.grasp,
                                         options),
                  1e-9);
      EXPECT_LT((result.X_WO.translation() - problem.X_WO_start.translation()).norm(), 0.01);
      EXPECT_LT(RotationAngle(result.X_WO.linear().transpose() * problem.X_WO_start.linear()),
                0.15);
    }
  }
}

// The general-mesh chart (tangent plane of the sampled face) on the box: contacts sampled on
// the start contacts' faces.
TEST(GsProjectorTest, TangentPlaneChartProjectsOnTheBox) {
  const Problem problem = SeedProblem("box_reorientation");
  GsProjectionOptions options;
  options.chart = SurfaceChart::kTangentPlane;
  options.return_feasible_samples = false;
  GsProjector projector(problem.hand, problem.object, options);
  RandomGenerator rng(6005);
  int successes = 0;
  for (int i = 0; i < 6; ++i) {
    const GsSample sample = PerturbedSample(problem, {0, 1, 2, 3}, 0.003, 0.05, 0.05, &rng);
    const GsProjectionResult result = projector.Project(sample);
    if (result.status != SolverStatus::kSuccess) continue;
    ++successes;
    ExpectValidConfiguration(problem, sample, result);
  }
  EXPECT_GE(successes, 5);
}

// The stop predicate is polled at every Ipopt iteration: one that fires at its k-th poll
// ends the solve after at most k iterations, not converged; one that never fires leaves the
// result exactly as without a predicate.
TEST(GsProjectorTest, StopPredicateCutsTheSolveShort) {
  const Problem problem = SeedProblem("sphere_reorientation");
  GsProjectionOptions options;
  options.return_feasible_samples = false;
  RandomGenerator rng(6007);
  const GsSample sample = PerturbedSample(problem, {0, 1, 2, 3}, 0.015, 0.4, 0.3, &rng);
  GsProjector free_running(problem.hand, problem.object, options);
  const GsProjectionResult reference = free_running.Project(sample);
  ASSERT_GT(reference.iterations, 3);

  GsProjector never(problem.hand, problem.object, options);
  int never_polls = 0;
  never.SetStop([&never_polls] {
    ++never_polls;
    return false;
  });
  const GsProjectionResult unstopped = never.Project(sample);
  EXPECT_GT(never_polls, reference.iterations);  // iteration 0 is polled too
  EXPECT_EQ(unstopped.status, reference.status);
  EXPECT_EQ(unstopped.iterations, reference.iterations);
  EXPECT_EQ(unstopped.X_WO.matrix(), reference.X_WO.matrix());

  GsProjector stopped(problem.hand, problem.object, options);
  int polls = 0;
  stopped.SetStop([&polls] { return ++polls >= 3; });
  const GsProjectionResult cut = stopped.Project(sample);
  EXPECT_EQ(polls, 3);
  EXPECT_LE(cut.iterations, 2);
  EXPECT_FALSE(cut.converged);
  EXPECT_NE(cut.status, SolverStatus::kSuccess);
}

// A sample already in GS_4 is its own projection. The shortcut (no Ipopt) and Ipopt itself
// (run on the same samples) agree: Ipopt returns the sample at distance ~0 too.
TEST(GsProjectorTest, FeasibleSamplesAreReturnedWithoutIpopt) {
  const Problem problem = SeedProblem("sphere_reorientation");
  GsProjectionOptions ipopt_options;
  ipopt_options.joint_weight = 0.0;
  ipopt_options.return_feasible_samples = false;
  GsProjector shortcut(problem.hand, problem.object);
  GsProjector ipopt(problem.hand, problem.object, ipopt_options);
  RandomGenerator rng(6006);
  int feasible = 0;
  for (int i = 0; i < 10; ++i) {
    const GsSample sample = PerturbedSample(problem, {0, 1, 2, 3}, 0.003, 0.05, 0.05, &rng);
    const GsProjectionResult direct = shortcut.Project(sample);
    if (direct.iterations > 0) continue;  // the sample was not feasible: Ipopt ran
    ++feasible;
    ASSERT_EQ(direct.status, SolverStatus::kSuccess);
    EXPECT_EQ(direct.distance, 0.0);
    EXPECT_EQ(direct.X_WO.matrix(), sample.X_WO.matrix());
    for (std::size_t j = 0; j < sample.grasp.contacts.size(); ++j) {
      EXPECT_EQ(direct.grasp.contacts[j].point.p_OS, sample.grasp.contacts[j].point.p_OS);
    }
    ExpectValidConfiguration(problem, sample, direct);
    const GsProjectionResult solved = ipopt.Project(sample);
    ASSERT_EQ(solved.status, SolverStatus::kSuccess);
    EXPECT_GT(solved.iterations, 0);
    EXPECT_LT(solved.distance, 1e-10);
    EXPECT_LT((solved.X_WO.translation() - sample.X_WO.translation()).norm(), 1e-6);
  }
  EXPECT_GE(feasible, 5);  // small perturbations of a valid grasp stay reachable
}

}  // namespace
}  // namespace dexplan

namespace dexplan {
namespace {

// The Newton projection and Ipopt on the same samples (two implementations of one
// projection): the Newton point is a valid configuration wherever it succeeds, it succeeds
// on most samples Ipopt projects, its distance to the sample is no more than Ipopt's where
// both converge, and where it fails Ipopt takes over with Ipopt's own result.
void CompareNewtonWithIpopt(const std::string& problem_name, SurfaceChart chart,
                            double max_translation, double max_angle, double contact_angle,
                            std::uint64_t seed) {
  const Problem problem = SeedProblem(problem_name);
  GsProjectionOptions ipopt_options;
  ipopt_options.return_feasible_samples = false;
  ipopt_options.chart = chart;
  GsProjectionOptions newton_options = ipopt_options;
  newton_options.method = ProjectionMethod::kNewton;
  GsProjector ipopt(problem.hand, problem.object, ipopt_options);
  GsProjector newton(problem.hand, problem.object, newton_options);
  RandomGenerator rng(seed);
  int ipopt_successes = 0, newton_points = 0, both_converged = 0, fallbacks = 0;
  const int trials = 40;
  for (int i = 0; i < trials; ++i) {
    const GsSample sample =
        PerturbedSample(problem, {0, 1, 2, 3}, max_translation, max_angle, contact_angle, &rng);
    const GsProjectionResult a = ipopt.Project(sample);
    const GsProjectionResult b = newton.Project(sample);
    if (a.status == SolverStatus::kSuccess) ++ipopt_successes;
    if (b.newton) {
      ++newton_points;
      EXPECT_EQ(b.status, SolverStatus::kSuccess);
      EXPECT_EQ(b.iterations, 0);  // no Ipopt
      EXPECT_LE(b.residual, newton_options.tolerance);
      ExpectValidConfiguration(problem, sample, b);
      if (a.converged && b.converged) {
        // Both stopped at a KKT point of the same objective: Newton's is no farther from
        // the sample than Ipopt's (which stops at its own tolerance, so it may be a little
        // farther; near-feasible samples have distances of 1e-5) and the two are close.
        ++both_converged;
        EXPECT_LE(b.distance, a.distance + 1e-6 * (1.0 + a.distance)) << "sample " << i;
        EXPECT_NEAR(b.distance, a.distance, 1e-4 * (1.0 + a.distance)) << "sample " << i;
      }
    } else {
      ++fallbacks;
      // Ipopt from the same start: the result Ipopt alone gives.
      EXPECT_EQ(b.status, a.status);
      EXPECT_EQ(b.iterations, a.iterations);
      EXPECT_EQ(b.distance, a.distance);
    }
  }
  EXPECT_GE(ipopt_successes, trials * 3 / 4);
  EXPECT_GE(newton_points, ipopt_successes * 9 / 10) << fallbacks << " fallbacks";
  EXPECT_GE(both_converged, newton_points / 2);
}

TEST(GsProjectorNewtonTest, AgreesWithIpoptOnTheSphere) {
  CompareNewtonWithIpopt("sphere_reorientation", SurfaceChart::kAuto, 0.015, 0.4, 0.3, 7001);
}

TEST(GsProjectorNewtonTest, AgreesWithIpoptOnTheBoxTangentPlaneChart) {
  CompareNewtonWithIpopt("box_reorientation", SurfaceChart::kTangentPlane, 0.003, 0.05, 0.05,
                         7002);
}

TEST(GsProjectorNewtonTest, AgreesWithIpoptOnThePencil) {
  CompareNewtonWithIpopt("pencil_inverting", SurfaceChart::kAuto, 0.005, 0.2, 0.1, 7003);
}

}  // namespace
}  // namespace dexplan
