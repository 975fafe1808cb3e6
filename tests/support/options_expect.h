#pragma once
// One checker for the Validate(std::string* why) contract of every options
// struct (docs/style.md items 6 and 16): kInvalidInput, and a message that
// names the struct and the field and says what it got.

#include <gtest/gtest.h>

#include <string>

#include "concord/models/status.h"

namespace concord::testing {

template <class Options>
::testing::AssertionResult RejectsNaming(const Options& options, const std::string& type, const std::string& field) {
  std::string why;
  const Status s = options.Validate(&why);
  if (s != Status::kInvalidInput)
    return ::testing::AssertionFailure() << type << " accepted, status " << StatusName(s)
                                         << " (expected a rejection of " << field << ")";
  if (why.find(type + "." + field) == std::string::npos)
    return ::testing::AssertionFailure() << "message does not name " << type << "." << field << ": " << why;
  if (why.find("got") == std::string::npos && why.find("= ") == std::string::npos)
    return ::testing::AssertionFailure() << "message does not say the value: " << why;
  return ::testing::AssertionSuccess() << why;
}

// The defaults pass, and after `breaks` changes one field of them,
// RejectsNaming(type, field) holds.
template <class Options, class Break>
::testing::AssertionResult DefaultsPassAndBreaking(Break&& breaks, const std::string& type, const std::string& field) {
  Options options;
  std::string why;
  if (options.Validate(&why) != Status::kSolved) return ::testing::AssertionFailure() << type << "{} rejected: " << why;
  breaks(options);
  return RejectsNaming(options, type, field);
}

template <class Options>
::testing::AssertionResult Accepts(const Options& options) {
  std::string why;
  const Status s = options.Validate(&why);
  if (s == Status::kSolved) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "rejected: " << why;
}

}  // namespace concord::testing
