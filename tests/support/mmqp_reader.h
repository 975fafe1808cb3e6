#pragma once
// The test suites' reader of QPs in "MMQP-text v1" (tests/data/README.md):
// the Maros–Mészáros subset (tests/data/maros) and the centralized ZBF-QP
// scenes (tests/data/zbf_centralized).

#include <map>
#include <string>

#include "concord/online/sparse_qp.h"

namespace concord::testing {

// Reads one file; a missing or unreadable file fails the calling test
// (EXPECT) and gives an empty problem.
online::SparseQpProblem ReadMmqp(const std::string& path);

// tests/data/maros/optimal.tsv: instance name → optimal objective.
std::map<std::string, double> ReadMarosOptimal();

}  // namespace concord::testing
