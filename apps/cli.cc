// SPDX-License-Identifier: BSD-3-Clause
#include "apps/cli.h"

#include <algorithm>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/commands.h"
#include "core/errors.h"
#include "core/version.h"

namespace dexplan::cli {

int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"dexplan: dexterous manipulation planning with probabilistic roadmaps in "
               "continuous grasp subspaces.",
               "dexplan"};
  app.set_version_flag("--version", std::string("dexplan ") + kVersion);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 success, 1 failure (e.g. no plan found), 2 bad input, "
             "3 internal error.");
  AddInspectCommand(&app, out);
  AddQualityCommand(&app, out, err);
  AddPlanCommand(&app, out, err);
  AddValidateCommand(&app, out, err);
  AddViewCommand(&app, out, err);
  AddBenchCommand(&app, out, err);
  AddGenerateCommand(&app, out, err);

  try {
    // CLI11 would say "A subcommand is required" for a mistyped command: name it instead.
    if (!args.empty() && !args.front().empty() && args.front()[0] != '-') {
      std::string names;
      bool known = false;
      for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
        names += (names.empty() ? "" : ", ") + command->get_name();
        known = known || command->check_name(args.front());
      }
      if (!known) {
        err << "dexplan: error: unknown command '" << args.front() << "' (commands: " << names
            << ")\n"
            << "Run 'dexplan --help' for usage.\n";
        return kExitBadInput;
      }
    }
    // CLI11 takes the arguments in reverse order.
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
    return kExitSuccess;
  } catch (const CLI::CallForHelp& e) {
    app.exit(e, out, err);
    return kExitSuccess;
  } catch (const CLI::CallForAllHelp& e) {
    app.exit(e, out, err);
    return kExitSuccess;
  } catch (const CLI::CallForVersion& e) {
    app.exit(e, out, err);
    return kExitSuccess;
  } catch (const CLI::ParseError& e) {
    err << "dexplan: error: " << e.what() << "\n"
        << "Run 'dexplan --help' for usage.\n";
    return kExitBadInput;
  } catch (const CommandFailure& e) {
    err << "dexplan: " << e.what() << "\n";
    return kExitFailure;
  } catch (const InputError& e) {
    err << "dexplan: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "dexplan: internal error: " << e.what() << "\n";
    return kExitInternalError;
  }
}

}  // namespace dexplan::cli
