#pragma once
// The one writer of gains files (docs/gains_format.md), on the design side:
// it stamps the provenance (problem, Concord version, time) and writes the
// text of gains::FormatGains. Reading is gains::Read*GainsFile
// (concord/gains/gains_file.h), which re-checks the certificate.

#include <string>

#include "concord/gains/gains.h"

namespace concord::design {

// Provenance for a design of `problem` read from `problem_source`, with this
// Concord's version and the current time (UTC, ISO 8601).
gains::Provenance MakeProvenance(const std::string& problem, const std::string& problem_source);

// Writes the file; throws std::runtime_error naming the path when it cannot.
void WriteGainsFile(const std::string& path, const gains::IsmcGains& g);
void WriteGainsFile(const std::string& path, const gains::LqrConsensusGains& g);

}  // namespace concord::design
