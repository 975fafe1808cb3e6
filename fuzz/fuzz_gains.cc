// The one gains reader (gains/gains_file.h), for both kinds. It never throws;
// whatever it certifies formats back to a file it certifies again with the
// same gains (the writer and the reader agree).

#include "concord/gains/gains_file.h"
#include "fuzz_target.h"

namespace {

template <class Result, class Parse>
void Check(const Result& r, Parse parse) {
  FUZZ_CHECK(r.certified() == (r.status == concord::gains::GainsStatus::kOk), "certified only when ok");
  if (!r.certified()) {
    FUZZ_CHECK(!r.message.empty(), "a refusal says why");
    return;
  }
  const auto again = parse(concord::gains::FormatGains(r.gains));
  FUZZ_CHECK(again.certified(), "a certified file formats to a certified file");
  FUZZ_CHECK(again.gains.K == r.gains.K, "the round trip keeps K");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = concord::fuzz::Text(data, size);
  try {
    Check(concord::gains::ParseIsmcGains(text), [](const std::string& t) { return concord::gains::ParseIsmcGains(t); });
    Check(concord::gains::ParseLqrConsensusGains(text),
          [](const std::string& t) { return concord::gains::ParseLqrConsensusGains(t); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: the gains reader threw: %s\n", e.what());
    std::abort();
  }
  return 0;
}
