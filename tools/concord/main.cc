// concord — consensus control of multi-agent systems under constraints.
// Thin: parses arguments, calls problems/. Exit status: 0 success (a definite
// answer), 1 no definite answer or run-time failure, 2 bad input. Every exit
// under --json prints exactly one JSON object on stdout (on 1 and 2 from
// here: status, message and, for bad input, field), and stderr carries one
// line (docs/architecture.md, command-line contract).

#include <algorithm>
#include <csignal>
#include <cstring>
#include <exception>
#include <iostream>
#include <map>
#include <new>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "command.h"
#include "concord/io/input_error.h"
#include "concord/io/one_line.h"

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

namespace {

// The answer of a failed run: one line on stderr and, under --json, one JSON
// object on stdout. `field` is empty for a run-time fault (exit 1).
int Failure(bool json, const std::string& who, int code, const std::string& message, const std::string& field) {
  const std::string line = io::OneLine(message);
  std::cerr << who << ": " << line << '\n';
  if (json) {
    nlohmann::json j = {{"status", code == 2 ? "invalid_input" : "error"}, {"message", line}};
    if (code == 2) j["field"] = field;
    std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  }
  return code;
}

}  // namespace
}  // namespace concord::tool

int main(int argc, char** argv) {
  using namespace concord::tool;
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, which the
  // writers report, instead of killing the process with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  // Before parsing: a command line CLI11 refuses still gets its JSON answer.
  const bool json_requested =
      std::any_of(argv + 1, argv + argc, [](const char* a) { return std::strcmp(a, "--json") == 0; });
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
    return Failure(json_requested, "concord", 2, std::string(e.what()) + " (see concord --help)", "command line");
  }
  for (CLI::App* sub : app.get_subcommands()) {
    const std::string who = "concord " + sub->get_name();
    const bool json = common.json || json_requested;
    try {
      return runners.at(sub->get_name())();
    } catch (const concord::io::InputError& e) {
      return Failure(json, who, 2, e.what(), e.field().empty() ? common.input : e.field());
    } catch (const std::invalid_argument& e) {
      return Failure(json, who, 2, e.what(), common.input);
    } catch (const std::bad_alloc&) {
      return Failure(json, who, 1, "error: out of memory", "");
    } catch (const std::exception& e) {
      return Failure(json, who, 1, std::string("error: ") + e.what(), "");
    }
  }
  return Failure(json_requested, "concord", 2, "a sub-command is required (see concord --help)", "command line");
}
