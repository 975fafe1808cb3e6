#pragma once
// The design module's public boundary for options (docs/style.md item 9):
// options that fail their Validate(std::string*) are a broken precondition,
// thrown as std::invalid_argument with Validate()'s message (which names the
// struct, the field, the value and the rule).

#include <stdexcept>
#include <string>

#include "concord/models/status.h"

namespace concord::design::internal {

template <class Options>
void ValidateOrThrow(const Options& options) {
  std::string why;
  if (options.Validate(&why) != Status::kSolved) throw std::invalid_argument(why);
}

}  // namespace concord::design::internal
