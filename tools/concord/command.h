#pragma once
// The `concord` command line: each sub-command lives in its own file
// (cmd_<name>.cc) and registers itself here, so main.cc never changes when a
// command is added.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace concord::tool {

// Options every sub-command takes (docs/architecture.md, command-line contract).
struct CommonOptions {
  bool json = false;              // one JSON object on stdout, nothing else
  std::vector<std::string> sets;  // --set path=value overrides of the problem file
  std::string input;              // the command's input file, set when it runs: the `field` of bad input
                                  // whose message names no field of its own
};

// A sub-command: `add` creates it on the app and returns a function that
// runs it (after parsing) and returns the exit status: 0 definite answer,
// 1 no definite answer or run-time error, 2 bad input.
struct Command {
  std::string name;
  int order = 100;  // position in --help
  std::function<std::function<int()>(CLI::App& app, CommonOptions& common)> add;
};

bool RegisterCommand(Command command);
const std::vector<Command>& Commands();

// Adds --json and --set to a sub-command.
void AddCommonOptions(CLI::App* sub, CommonOptions& common);

}  // namespace concord::tool
