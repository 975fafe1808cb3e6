#pragma once
// A sweep (problems/sweep_runner.h) on MPI ranks, with dynamic load
// balancing: rank 0 holds the counter of the pending cases in an MPI window,
// and every rank, rank 0 included, takes the next case with one atomic
// fetch-and-add (MPI_Fetch_and_op) on it, runs it in process and writes its
// result file. Long and short cases so spread themselves over the ranks. When
// every rank is done, rank 0 writes the table from the case files, so it is
// byte-identical to a serial run's.
//
// The caller has initialised MPI (MpiSession). Every rank must call with the
// same manifest and folder; the result is the same on every rank.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "concord/problems/sweep_manifest.h"

namespace concord::distributed {

// MPI_Init_thread / MPI_Finalize for the life of the object.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0;
  int size_ = 1;
};

struct MpiSweepResult {
  // 0 every case definite, 1 some not (or a run-time fault on a rank),
  // 2 bad input (e.g. the folder holds another sweep).
  int exit_code = 1;
  std::string message;            // one line (on a fault: which rank, what)
  nlohmann::ordered_json report;  // rank 0: as `concord sweep --json` prints
};

MpiSweepResult RunSweepOnRanks(const problems::SweepManifest& manifest, const std::filesystem::path& out,
                               bool show_progress);

}  // namespace concord::distributed
