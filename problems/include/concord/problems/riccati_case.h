#pragma once
// A CARE or DARE given as JSON, the input of `concord riccati` (the format of
// tests/data/riccati/): `kind` ("care" or "dare"), `A` (n×n), `B` (n×m), `Q`
// (n×n), `R` (m×m), optional `S` (n×m) and `E` (n×n), null meaning absent.
// Every other field is metadata and ignored, except `n` and `m`, which must
// agree with the matrices. `--set` overrides the fields above (`A`,
// `A[0][1]`, `kind`, …; the value as YAML flow) before the checks, so they
// are checked exactly like the file.
//
// Throws InputError naming the field (`B`, `A[1][0]`, `n`) or the place in
// the file: text that is not UTF-8 or holds control bytes, nesting deeper
// than io::kMaxNestingDepth, invalid JSON, a number too large for a double,
// a missing field, an object or a string where a matrix or a number belongs
// (complex matrices, `{"re": …, "im": …}`, are not supported), sizes that
// disagree. The solvers' own preconditions (R ≻ 0, …) are checked by them.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace concord::problems {

struct RiccatiCase {
  bool discrete = false;             // "dare"
  Eigen::MatrixXd A, B, Q, R, S, E;  // S, E empty when absent
};

RiccatiCase ParseRiccatiCase(std::string_view text, const std::vector<std::string>& sets = {},
                             const std::string& source = "<string>");
// Reads the file (io::ReadInputFile: a missing or unreadable file is InputError).
RiccatiCase ReadRiccatiCaseFile(const std::string& path, const std::vector<std::string>& sets = {});

}  // namespace concord::problems
