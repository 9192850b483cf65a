// SPDX-License-Identifier: BSD-3-Clause
// `dexplan generate --class C --seed S --out DIR`: a random problem for the planner soak
// (bench/problem_generator.h): a mesh file and a problem YAML. With --mesh, a problem for
// the user's own object, with --start-turn and --turn fixing the start and goal poses.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "apps/cli.h"
#include "apps/commands.h"
#include "bench/problem_generator.h"
#include "core/errors.h"
#include "core/hand_loader.h"
#include "core/object_model.h"

namespace dexplan::cli {
namespace {

struct GenerateArgs {
  std::string object_class = "hull";
  std::uint64_t seed = 1;
  std::string out;
  std::string hand = "configs/hands/four_finger_hand.yaml";
  int attempts = ProblemGeneratorOptions{}.max_attempts;
  std::string mesh;
  double scale = 1.0;
  std::string name;
  std::vector<double> start_turn;  // axis x, y, z, angle (deg)
  std::vector<double> turn;        // axis x, y, z, angle (deg)
};

// An axis-angle option "x,y,z,deg" as a rotation.
Eigen::AngleAxisd AxisAngle(const std::vector<double>& v, const char* option) {
  const Eigen::Vector3d axis(v[0], v[1], v[2]);
  if (!axis.allFinite() || !(axis.norm() > 0) || !std::isfinite(v[3])) {
    throw InputError(fmt::format("{}: expected AXIS_X,AXIS_Y,AXIS_Z,DEGREES with a non-zero "
                                 "axis, got {},{},{},{}",
                                 option, v[0], v[1], v[2], v[3]));
  }
  return Eigen::AngleAxisd(v[3] * std::numbers::pi / 180.0, axis.normalized());
}

}  // namespace

void AddGenerateCommand(CLI::App* app, std::ostream& out, std::ostream& err) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app->add_subcommand(
      "generate",
      "Write a problem (a mesh file and a problem YAML): a random object of the given class "
      "(or your mesh, --mesh), a random start pose and a turned goal, with grasps that pass "
      "every validity check and let some finger go. Prints the YAML path. Exit 1 if no valid "
      "grasp was found.");
  cmd->add_option("--class", args->object_class,
                  "Object class: hull, extrusion, boxes (L/T/U blocks) or torus")
      ->check(CLI::IsMember({"hull", "extrusion", "boxes", "torus"}));
  cmd->add_option("--seed", args->seed, "Seed of every random choice (same seed, same files)");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->required();
  cmd->add_option("--hand", args->hand, "Hand file (docs/hand-format.md)");
  cmd->add_option("--attempts", args->attempts,
                  "Candidate configurations tried for the start and for the goal")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--mesh", args->mesh,
                  "Use this closed mesh (.off, .obj or .stl; metres unless --scale) as the "
                  "object instead of a random one; --class is then ignored");
  cmd->add_option("--scale", args->scale, "Scale of --mesh's coordinates to metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--name", args->name,
                  "Problem name and file stem with --mesh (default: the mesh file's stem)");
  cmd->add_option("--start-turn", args->start_turn,
                  "Start orientation AXIS_X,AXIS_Y,AXIS_Z,DEGREES: the object frame turned so "
                  "from the world's (default: uniformly random)")
      ->delimiter(',')
      ->expected(4);
  cmd->add_option("--turn", args->turn,
                  "Goal turn AXIS_X,AXIS_Y,AXIS_Z,DEGREES about the object's reference point, "
                  "axis in the world frame (default: random, see docs/problem-format.md)")
      ->delimiter(',')
      ->expected(4);
  cmd->callback([args, &out, &err] {
    ProblemGeneratorOptions options;
    options.seed = args->seed;
    options.object_class = *ParseObjectClass(args->object_class);
    options.max_attempts = args->attempts;
    if (!args->mesh.empty()) {
      options.mesh = LoadMeshFile(args->mesh, args->scale);
      options.name =
          args->name.empty() ? std::filesystem::path(args->mesh).stem().string() : args->name;
    }
    if (!args->start_turn.empty()) {
      options.start_rotation = AxisAngle(args->start_turn, "--start-turn").toRotationMatrix();
    }
    if (!args->turn.empty()) options.turn = AxisAngle(args->turn, "--turn");
    if (args->hand == GenerateArgs{}.hand && !std::filesystem::exists(args->hand)) {
      throw InputError(fmt::format(
          "{}: no such file (the default --hand, relative to the current directory: run from "
          "the source tree or pass --hand FILE)",
          args->hand));
    }
    const HandModel hand = LoadHandFile(args->hand);
    GeneratedProblem problem;
    try {
      problem = GenerateProblem(hand, options);
    } catch (const InputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw CommandFailure(e.what());
    }
    const auto yaml = WriteGeneratedProblem(problem, hand, args->hand, args->out);
    err << fmt::format("generate: {} triangles; start after {} candidates, goal after {}\n",
                       problem.mesh.triangles.size(), problem.start_attempts,
                       problem.goal_attempts);
    out << yaml.string() << "\n";
  });
}

}  // namespace dexplan::cli
