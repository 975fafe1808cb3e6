#pragma once
// Where `concord design -o FILE` puts the gains (private to
// concord_problems): FILE ending in ".mat" (any case) gets the MAT export
// (design/gains_mat_writer.h, with the problem's graph), any other name the
// JSON gains file (design/gains_writer.h). Both are written atomically and
// throw std::runtime_error naming the path when they cannot be.

#include <string>

#include "concord/gains/gains.h"
#include "concord/models/graph.h"

namespace concord::problems::internal {

void WriteDesignedGains(const std::string& path, const gains::IsmcGains& g, const models::Graph& graph);
void WriteDesignedGains(const std::string& path, const gains::LqrConsensusGains& g, const models::Graph& graph);

}  // namespace concord::problems::internal
