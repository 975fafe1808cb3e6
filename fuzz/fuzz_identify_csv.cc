// The identification record reader (design/hysteresis_identification.h):
// a record that reads has three columns of equal length, every value finite.

#include "concord/design/hysteresis_identification.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  concord::fuzz::ExpectOnlyInputErrors([&] {
    const concord::design::HysteresisRecord r =
        concord::design::ParseHysteresisRecordCsv(concord::fuzz::Text(data, size), "fuzz.csv");
    FUZZ_CHECK(r.t.size() == r.omega.size() && r.t.size() == r.u.size(), "columns of equal length");
    FUZZ_CHECK(r.t.allFinite() && r.omega.allFinite() && r.u.allFinite(), "every value finite");
  });
  return 0;
}
