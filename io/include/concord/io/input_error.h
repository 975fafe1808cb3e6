#pragma once
// Bad input from a file or the command line (exit status 2). The message is
// one line naming the field, the value and the rule it breaks; `field()` is
// what the command line's JSON answer calls `field`: the field's path
// (`agents[2].x0`, `/gains/K/0/1`, `A[1][0]`) or, where the input has no
// fields, the place in the file (`control1.dat-s:12`). Every reader of every
// module throws this one type, so the command line needs one handler.

#include <stdexcept>
#include <string>

namespace concord::io {

class InputError : public std::invalid_argument {
 public:
  // A message with no field of its own.
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
  // "<path>: <rule>, got <value>" — the form every validator uses; the field is `path`.
  InputError(const std::string& path, const std::string& rule, const std::string& value)
      : std::invalid_argument(path + ": " + rule + (value.empty() ? std::string() : ", got " + value)), field_(path) {}
  // A message written in full, and the field it names.
  static InputError At(std::string field, const std::string& message) {
    InputError e(message);
    e.field_ = std::move(field);
    return e;
  }
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace concord::io
