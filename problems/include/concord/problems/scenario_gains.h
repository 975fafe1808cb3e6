#pragma once
// The offline gains a scenario runs with, always through the one gains
// reader (concord/gains/gains_file.h): from a file (`--gains FILE`) or from
// the design run in process, exactly as `concord design -o` would write it.
// What the reader is told to expect comes from the problem: the sizes, the
// plant and the graph. A refused file is bad input (InputError, exit 2)
// naming the file and the field as a JSON pointer.

#include <nlohmann/json.hpp>
#include <string>

#include "concord/gains/gains_file.h"
#include "concord/problems/problem.h"

namespace concord::problems {

// What a Chapter 2 / Chapter 6 problem requires of its gains.
gains::IsmcExpectation IsmcExpectationFor(const Problem& p);
gains::LqrConsensusExpectation LqrConsensusExpectationFor(const Problem& p);

// Reads `path`; throws InputError("--gains PATH: FIELD: message") when refused.
gains::IsmcGains LoadIsmcGains(const Problem& p, const std::string& path);
gains::LqrConsensusGains LoadLqrConsensusGains(const Problem& p, const std::string& path);
// The same checks on a gains file's text from memory (InputError, as a file).
gains::IsmcGains ParseIsmcGainsText(const Problem& p, const std::string& text);
gains::LqrConsensusGains ParseLqrConsensusGainsText(const Problem& p, const std::string& text);
// The same checks on a design's in-process gains (DesignOutcome::gains);
// throws std::runtime_error when refused (the design's own output is wrong).
gains::IsmcGains IsmcGainsFromDesign(const Problem& p, const nlohmann::json& designed);
gains::LqrConsensusGains LqrConsensusGainsFromDesign(const Problem& p, const nlohmann::json& designed);

}  // namespace concord::problems
