// concord-mpi sweep MANIFEST.yaml --out DIR [--json]
// The sweep of `concord sweep` on MPI ranks (distributed/mpi_sweep.h):
//   mpirun -np 8 concord-mpi sweep problems/data/sweeps/ch6_safety_campaign.yaml --out campaign
// Rank 0 prints the answer (one line, or one JSON object under --json);
// every rank exits with the same status: 0 every case definite, 1 not (or a
// run-time fault), 2 bad input.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "concord/distributed/mpi_sweep.h"
#include "concord/problems/input_error.h"
#include "concord/problems/interrupt.h"
#include "concord/problems/sweep_manifest.h"

int main(int argc, char** argv) {
  concord::distributed::MpiSession mpi(&argc, &argv);
  CLI::App app{"concord-mpi — concord's sweeps on MPI ranks"};
  app.require_subcommand(1);
  std::string manifest_path, out;
  bool json = false;
  auto* sweep = app.add_subcommand("sweep", "Run a sweep manifest's cases over the ranks; rank 0 writes the table");
  sweep->add_option("MANIFEST", manifest_path, "sweep manifest (YAML, docs/sweep_format.md)")->required();
  sweep->add_option("--out", out, "sweep folder (case results, results.csv/json, index.html)")->required();
  sweep->add_flag("--json", json, "Print one JSON object on stdout (rank 0) and nothing else");
  const bool speaker = mpi.rank() == 0;
  auto answer = [&](int code, const std::string& message, const std::string& field) {
    if (!speaker) return code;
    std::cerr << "concord-mpi sweep: " << message << '\n';
    if (json) {
      nlohmann::ordered_json j = {{"status", code == 2 ? "invalid_input" : "error"}, {"message", message}};
      if (!field.empty()) j["field"] = field;
      std::cout << j.dump() << '\n';
    }
    return code;
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (speaker) return app.exit(e);
    return e.get_exit_code() == 0 ? 0 : 2;
  }
  try {
    const concord::problems::SweepManifest manifest = concord::problems::LoadSweepManifest(manifest_path);
    concord::problems::InstallInterruptHandler();
    const concord::distributed::MpiSweepResult r =
        concord::distributed::RunSweepOnRanks(manifest, out, !json && speaker && ::isatty(2) == 1);
    if (r.report.is_null()) return answer(r.exit_code, r.message, "");
    if (speaker) {
      if (json) {
        nlohmann::ordered_json j = r.report;
        j["exit_status"] = r.exit_code;
        std::cout << j.dump() << '\n';
      } else {
        std::cout << r.message << '\n';
      }
    }
    return r.exit_code;
  } catch (const concord::problems::InputError& e) {
    return answer(2, e.what(), e.field());
  } catch (const std::invalid_argument& e) {
    return answer(2, e.what(), "");
  } catch (const std::exception& e) {
    return answer(1, e.what(), "");
  }
}
