#include "concord/distributed/mpi_sweep.h"

#include <mpi.h>

#include <stdexcept>
#include <vector>

#include "concord/problems/input_error.h"
#include "concord/problems/interrupt.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/sweep_runner.h"
#include "concord/problems/sweep_table.h"

namespace concord::distributed {
namespace {

void BroadcastString(std::string& s, int root) {
  long n = static_cast<long>(s.size());
  MPI_Bcast(&n, 1, MPI_LONG, root, MPI_COMM_WORLD);
  s.resize(static_cast<size_t>(n));
  if (n > 0) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD);
}

// The shared counter: rank 0's one long, incremented atomically by any rank.
class CaseCounter {
 public:
  CaseCounter() {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    const MPI_Aint bytes = rank == 0 ? static_cast<MPI_Aint>(sizeof(long)) : 0;
    MPI_Win_allocate(bytes, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD, &base_, &window_);
    if (rank == 0) *base_ = 0;
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Win_lock_all(0, window_);
  }
  ~CaseCounter() {
    MPI_Win_unlock_all(window_);
    MPI_Win_free(&window_);
  }
  CaseCounter(const CaseCounter&) = delete;
  CaseCounter& operator=(const CaseCounter&) = delete;
  long Next() {
    const long one = 1;
    long previous = 0;
    MPI_Fetch_and_op(&one, &previous, MPI_LONG, 0, 0, MPI_SUM, window_);
    MPI_Win_flush(0, window_);
    return previous;
  }

 private:
  long* base_ = nullptr;
  MPI_Win window_ = MPI_WIN_NULL;
};

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

MpiSweepResult RunSweepOnRanks(const problems::SweepManifest& manifest, const std::filesystem::path& out,
                               bool show_progress) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MpiSweepResult result;

  // Rank 0 prepares the folder and lists what is pending; a bad folder
  // ends every rank with the same answer.
  int code = 0;
  std::string message;
  std::vector<long> pending;
  long in_sweep = problems::CaseCount(manifest);
  if (rank == 0) {
    try {
      problems::PrepareSweepFolder(manifest, out);
      pending = problems::PendingCases(manifest, out);
    } catch (const std::invalid_argument& e) {
      code = 2;
      message = e.what();
    } catch (const std::exception& e) {
      code = 1;
      message = e.what();
    }
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (code != 0) {
    BroadcastString(message, 0);
    result.exit_code = code;
    result.message = message;
    return result;
  }
  long count = static_cast<long>(pending.size());
  MPI_Bcast(&count, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  pending.resize(static_cast<size_t>(count));
  if (count > 0) MPI_Bcast(pending.data(), static_cast<int>(count), MPI_LONG, 0, MPI_COMM_WORLD);

  // Every rank takes cases from rank 0's counter until none are left.
  long ran = 0;
  {
    CaseCounter counter;
    problems::ProgressReporter progress(show_progress && rank == 0);
    try {
      ran = problems::RunPendingCases(
          manifest, out, pending, [&counter] { return counter.Next(); }, "rank " + std::to_string(rank), &progress,
          problems::InterruptRequested);
    } catch (const std::invalid_argument& e) {
      code = 2;
      message = "rank " + std::to_string(rank) + ": " + e.what();
    } catch (const std::exception& e) {
      code = 1;
      message = "rank " + std::to_string(rank) + ": " + e.what();
    }
    MPI_Barrier(MPI_COMM_WORLD);  // every rank's cases are written
  }

  // The worst answer of any rank, with its message.
  struct {
    int code;
    int rank;
  } mine{code, rank}, worst{0, 0};
  MPI_Allreduce(&mine, &worst, 1, MPI_2INT, MPI_MAXLOC, MPI_COMM_WORLD);
  BroadcastString(message, worst.rank);
  long ran_total = 0;
  MPI_Reduce(&ran, &ran_total, 1, MPI_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  if (worst.code != 0) {
    result.exit_code = worst.code;
    result.message = message;
    return result;
  }

  // Rank 0 writes the table.
  int table_code = 0;
  if (rank == 0) {
    try {
      const problems::SweepTableSummary table = problems::WriteSweepTable(manifest, out);
      table_code = table.exit_code();
      result.report = {
          {"sweep", manifest.name},           {"cases", in_sweep}, {"out", out.string()},    {"ranks", size},
          {"already_done", in_sweep - count}, {"ran", ran_total},  {"table", table.ToJson()}};
      result.message = "sweep " + manifest.name + " on " + std::to_string(size) + " ranks: ran " +
                       std::to_string(ran_total) + " cases (" + std::to_string(in_sweep - count) + " already done); " +
                       std::to_string(table.definite) + " of " + std::to_string(table.cases) +
                       " with a definite answer; table " + (out / "results.csv").string();
    } catch (const std::invalid_argument& e) {
      table_code = 2;
      result.message = e.what();
    } catch (const std::exception& e) {
      table_code = 1;
      result.message = e.what();
    }
  }
  MPI_Bcast(&table_code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  result.exit_code = table_code;
  if (problems::InterruptRequested() && result.exit_code == 0) result.exit_code = 1;
  return result;
}

}  // namespace concord::distributed
