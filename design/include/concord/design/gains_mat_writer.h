#pragma once
// The gains as a MAT file (MAT v5, compressed; MATLAB, Octave,
// scipy.io.loadmat): what `concord design PROBLEM -o gains.mat` writes.
// The same content as the JSON gains file (gains_writer.h) under the names
// of docs/gains_format.md ("MAT files"): the gains at the top level (`K`,
// `Psi`, `M`, `epsilon`, `tau_max`, `gamma` for Chapter 2; `K`, `c`, `P` for
// Chapter 6), `schema`, `schema_version`, `controller_kind`, the structs
// `provenance`, `problem` and `certificate` (the JSON objects field by
// field), plus the design's graph: its Laplacian `L` (N×N), its eigenvalues
// `L_eigenvalues` and, for Chapter 6, the leader pinning gains `b`.
//
// A MAT file is an export for other tools: Concord reads gains from the
// JSON file only (it carries the digest the reader checks).

#include <string>

#include "concord/gains/gains.h"
#include "concord/models/graph.h"

namespace concord::design {

// True when `path` ends in ".mat" (any case): the file `design -o` writes as MAT.
bool IsMatFilePath(const std::string& path);

// Write the file atomically (complete or absent); throw std::runtime_error
// naming the path when it cannot be written. `graph` is the graph the design
// was made for (N agents, as the gains).
void WriteGainsMatFile(const std::string& path, const gains::IsmcGains& g, const models::Graph& graph);
void WriteGainsMatFile(const std::string& path, const gains::LqrConsensusGains& g, const models::Graph& graph);

}  // namespace concord::design
