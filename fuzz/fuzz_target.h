#pragma once
// What every fuzz target shares (fuzz/README.md). A target reads one input
// the way the command line does and checks the contract on it: bad input is
// std::invalid_argument (io::InputError names its field), never another
// exception, a crash, a hang or a sanitizer report. FUZZ_CHECK reports a
// broken property by aborting, which libFuzzer (and the replay test) records.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#define FUZZ_CHECK(condition, what)                                               \
  do {                                                                            \
    if (!(condition)) {                                                           \
      std::fprintf(stderr, "fuzz check failed: %s (%s)\n", #condition, (what));  \
      std::abort();                                                               \
    }                                                                             \
  } while (0)

namespace concord::fuzz {

inline std::string_view Text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `read`; bad input (std::invalid_argument) is an answer, any other
// exception a finding.
template <class F>
void ExpectOnlyInputErrors(F&& read) {
  try {
    read();
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception: %s\n", e.what());
    std::abort();
  }
}

}  // namespace concord::fuzz
