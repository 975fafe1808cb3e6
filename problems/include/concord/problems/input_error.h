#pragma once
// Bad input from a file or the command line: the message names the field
// path (e.g. `agents[2].x0`), the value and the rule it breaks. The command
// line turns it into exit status 2.

#include <stdexcept>
#include <string>

namespace concord::problems {

class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
  // "<path>: <rule>, got <value>" — the form every validator uses.
  InputError(const std::string& path, const std::string& rule, const std::string& value)
      : std::invalid_argument(path + ": " + rule + (value.empty() ? std::string() : ", got " + value)) {}
};

}  // namespace concord::problems
