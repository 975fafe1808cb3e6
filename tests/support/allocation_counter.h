#pragma once
// Heap-allocation counter for the "no allocation in a step" checks of the
// online code (STYLE: a controller's step never allocates). Linking a test
// that calls AllocationCount() replaces the global operator new/delete of
// that test executable with counting versions and, outside AddressSanitizer
// builds (which own malloc), interposes malloc and realloc as well so that Eigen's
// allocator (std::malloc) is counted too.

#if !defined(__SANITIZE_ADDRESS__)
// Defined when malloc and realloc are counted as well.
#define CONCORD_TEST_COUNTS_MALLOC 1
#endif

namespace concord::testing {

// Heap allocations made by this process so far.
long AllocationCount();

}  // namespace concord::testing
