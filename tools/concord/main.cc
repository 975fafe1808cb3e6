// concord — consensus control of multi-agent systems under constraints.
// Thin: parses arguments, calls problems/. Exit status: 0 success (a definite
// answer), 1 no definite answer or run-time failure, 2 bad input.

#include <algorithm>
#include <exception>
#include <iostream>
#include <map>
#include <stdexcept>

#include "command.h"
#include "concord/problems/input_error.h"

namespace concord::tool {

std::vector<Command>& MutableCommands() {
  static std::vector<Command> commands;
  return commands;
}

bool RegisterCommand(Command command) {
  MutableCommands().push_back(std::move(command));
  return true;
}

const std::vector<Command>& Commands() { return MutableCommands(); }

void AddCommonOptions(CLI::App* sub, CommonOptions& common) {
  sub->add_flag("--json", common.json, "Print one JSON object on stdout and nothing else");
  sub->add_option("--set", common.sets,
                  "Override a problem-file field: path=value (dot path with [i] indices, value as YAML flow)")
      ->type_name("PATH=VALUE");
}

}  // namespace concord::tool

int main(int argc, char** argv) {
  using namespace concord::tool;
  CLI::App app{"concord — consensus control of multi-agent systems under constraints"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "concord 0.1.0");
  CommonOptions common;
  std::vector<Command> commands = Commands();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  std::map<std::string, std::function<int()>> runners;
  for (const Command& c : commands) runners[c.name] = c.add(app, common);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "concord: " << e.what() << " (see concord --help)\n";
    return 2;
  }
  for (CLI::App* sub : app.get_subcommands()) {
    try {
      return runners.at(sub->get_name())();
    } catch (const concord::problems::InputError& e) {
      std::cerr << "concord " << sub->get_name() << ": " << e.what() << '\n';
      return 2;
    } catch (const std::invalid_argument& e) {
      std::cerr << "concord " << sub->get_name() << ": " << e.what() << '\n';
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "concord " << sub->get_name() << ": error: " << e.what() << '\n';
      return 1;
    }
  }
  return 2;
}
