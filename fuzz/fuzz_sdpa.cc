// The SDPA sparse reader (design/sdpa_format.h). A file that reads is valid
// (SdpProblem::Validate) and writes back to a file that reads the same.

#include <sstream>

#include "concord/design/sdpa_format.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  concord::fuzz::ExpectOnlyInputErrors([&] {
    std::istringstream in{std::string(concord::fuzz::Text(data, size))};
    const concord::design::SdpProblem p = concord::design::ParseSdpa(in, "fuzz.dat-s");
    p.Validate();
    std::ostringstream out;
    concord::design::WriteSdpa(p, out);
    std::istringstream again(out.str());
    const concord::design::SdpProblem q = concord::design::ParseSdpa(again, "round trip");
    FUZZ_CHECK(q.block_sizes == p.block_sizes, "the round trip keeps the blocks");
    FUZZ_CHECK(q.num_variables() == p.num_variables(), "the round trip keeps m");
  });
  return 0;
}
