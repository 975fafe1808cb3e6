#include "internal/gains_output.h"

#include "concord/design/gains_mat_writer.h"
#include "concord/design/gains_writer.h"

namespace concord::problems::internal {
namespace {

template <class Gains>
void Write(const std::string& path, const Gains& g, const models::Graph& graph) {
  if (design::IsMatFilePath(path)) {
    design::WriteGainsMatFile(path, g, graph);
  } else {
    design::WriteGainsFile(path, g);
  }
}

}  // namespace

void WriteDesignedGains(const std::string& path, const gains::IsmcGains& g, const models::Graph& graph) {
  Write(path, g, graph);
}

void WriteDesignedGains(const std::string& path, const gains::LqrConsensusGains& g, const models::Graph& graph) {
  Write(path, g, graph);
}

}  // namespace concord::problems::internal
