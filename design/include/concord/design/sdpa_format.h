#pragma once
// SDPA sparse format (`.dat-s`, the format of SDPLIB), reader and writer.
//
// Layout, as real files write it:
//   "comment lines (starting with `"` or `*`) before the header
//   m                      number of variables y (= constraint matrices F_1..F_m)
//   nblocks                number of blocks
//   n_1 n_2 ...            block sizes; negative = diagonal (LP) block
//   c_1 c_2 ... c_m        objective, may be written {+1.0,+2.0,...}
//   k b i j v              entry (i, j) of block b of F_k (k = 0..m), 1-based,
//                          one per line; (i, j) and (j, i) are the same entry.
// Separators in the header: blanks, `,`, `{`, `}`, `(`, `)`.

#include <iosfwd>
#include <string>

#include "concord/design/sdp_problem.h"

namespace concord::design {

// Parses an SDPA sparse file from `in`. `source_name` is used in messages.
// Throws std::invalid_argument with "<source_name> line N: <reason>" for a
// malformed file: missing or wrong counts, an entry with the wrong number of
// fields, a matrix/block/row/column index out of range, an off-diagonal
// entry in a diagonal block, the same entry given twice with different
// values, a non-finite number (NaN, inf), a non-integer index.
// The same entry given twice with the same value is accepted once.
SdpProblem ParseSdpa(std::istream& in, const std::string& source_name = "<input>");
// Reads the file at `path` (throws std::invalid_argument if it cannot be
// opened or is malformed).
SdpProblem ReadSdpaFile(const std::string& path);

// Writes `problem` in SDPA sparse format with 17 significant digits (the
// round trip is exact). `comment` (may be empty) becomes a leading `"` line.
void WriteSdpa(const SdpProblem& problem, std::ostream& out, const std::string& comment = "");
void WriteSdpaFile(const SdpProblem& problem, const std::string& path, const std::string& comment = "");

}  // namespace concord::design
