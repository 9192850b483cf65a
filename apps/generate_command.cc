// SPDX-License-Identifier: BSD-3-Clause
// `dexplan generate --class C --seed S --out DIR`: a random problem for the planner soak
// (bench/problem_generator.h): a mesh file and a problem YAML.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "apps/cli.h"
#include "apps/commands.h"
#include "bench/problem_generator.h"
#include "core/errors.h"
#include "core/hand_loader.h"

namespace dexplan::cli {
namespace {

struct GenerateArgs {
  std::string object_class = "hull";
  std::uint64_t seed = 1;
  std::string out;
  std::string hand = "configs/hands/four_finger_hand.yaml";
  int attempts = ProblemGeneratorOptions{}.max_attempts;
};

}  // namespace

void AddGenerateCommand(CLI::App* app, std::ostream& out, std::ostream& err) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app->add_subcommand(
      "generate",
      "Write a random problem (a mesh file and a problem YAML) for the planner soak: a random "
      "object of the given class, a random start pose and a turned goal, with grasps that pass "
      "every validity check. Prints the YAML path. Exit 1 if no valid grasp was found.");
  cmd->add_option("--class", args->object_class,
                  "Object class: hull, extrusion, boxes (L/T/U blocks) or torus")
      ->check(CLI::IsMember({"hull", "extrusion", "boxes", "torus"}));
  cmd->add_option("--seed", args->seed, "Seed of every random choice (same seed, same files)");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->required();
  cmd->add_option("--hand", args->hand, "Hand file (docs/hand-format.md)");
  cmd->add_option("--attempts", args->attempts,
                  "Candidate configurations tried for the start and for the goal")
      ->check(CLI::PositiveNumber);
  cmd->callback([args, &out, &err] {
    ProblemGeneratorOptions options;
    options.seed = args->seed;
    options.object_class = *ParseObjectClass(args->object_class);
    options.max_attempts = args->attempts;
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
