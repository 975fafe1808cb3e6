// The problem file and --set (problems/problem_loader.h). Input: the --set
// overrides, one per line, then a NUL byte, then the problem text; without a
// NUL the whole input is the problem text. A problem that loads is also
// inspected (as `concord inspect` does) when it is small.

#include "concord/problems/inspect.h"
#include "concord/problems/problem_loader.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in = concord::fuzz::Text(data, size);
  std::vector<std::string> sets;
  std::string_view text = in;
  if (const size_t nul = in.find('\0'); nul != std::string_view::npos) {
    std::string_view head = in.substr(0, nul);
    text = in.substr(nul + 1);
    while (!head.empty()) {
      const size_t eol = head.find('\n');
      sets.emplace_back(head.substr(0, eol));
      head = eol == std::string_view::npos ? std::string_view() : head.substr(eol + 1);
    }
  }
  concord::fuzz::ExpectOnlyInputErrors([&] {
    const concord::problems::Problem p = concord::problems::LoadProblemString(std::string(text), sets, "fuzz.yaml");
    FUZZ_CHECK(p.num_agents() >= 1, "a loaded problem has agents");
    FUZZ_CHECK(p.time.steps >= 1, "a loaded problem has steps");
    if (p.num_agents() <= 50) {
      const nlohmann::json facts = concord::problems::InspectProblem(p);
      facts.dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);  // valid UTF-8 throughout
    }
  });
  return 0;
}
