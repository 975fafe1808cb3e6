#pragma once
// The limits every reader enforces before it does work that grows with its
// input (docs/architecture.md, "Limits"). Input beyond a limit is bad input
// (exit status 2) with a message naming the limit; none of them is reached by
// a shipped file.

#include <cstddef>

namespace concord::io {

// Any input file (problem, gains, SDPA, Riccati, CSV), bytes. The largest
// shipped one is 4.4 MB (tests/data/riccati/scipy_care_case19.json).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;
// Nesting of lists and maps in a YAML problem file or a JSON file. The
// shipped files nest at most 6 deep.
inline constexpr int kMaxNestingDepth = 64;
// Nodes of a YAML document once every alias is expanded (the validator walks
// the expanded tree). The largest shipped problem has about 10⁴.
inline constexpr long kMaxYamlNodes = 1'000'000;
// Time steps of one run (time.steps, or time.horizon_s / time.step_s).
inline constexpr long kMaxSteps = 100'000'000;
// Agents of one problem: the graph is stored dense (N×N) and its spectrum is
// computed on load. The largest shipped scenario has 1000.
inline constexpr int kMaxAgents = 2000;
// Dense storage an SDP may need, bytes: the blocks as dense matrices and the
// m×m Schur complement, each counted once (the solver keeps a few copies).
inline constexpr double kMaxSdpDenseBytes = 2.0e9;

}  // namespace concord::io
