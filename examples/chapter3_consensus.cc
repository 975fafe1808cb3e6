// Chapter 3 in a few lines: load a problem file of controller kind
// `adaptive_backstepping_event_triggered` (default: the third-order example)
// and run its scenario runner, exactly as `concord simulate FILE --out DIR`.
//
//   example_chapter3_consensus [PROBLEM.yaml] [OUT_DIR]

#include <filesystem>
#include <iostream>

#include "concord/problems/problem_loader.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/scenario_registry.h"

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "problems/data/ch3_third_order.yaml";
  const std::filesystem::path out = argc > 2 ? argv[2] : "chapter3_results";
  try {
    const concord::problems::Problem p = concord::problems::LoadProblemFile(file);
    const concord::problems::Simulator* sim = concord::problems::FindSimulator(p.controller_kind);
    if (sim == nullptr) {
      std::cerr << "no simulator for controller kind " << p.controller_kind << '\n';
      return 2;
    }
    std::filesystem::create_directories(out);
    concord::problems::ProgressReporter progress(false);
    concord::problems::SimulateRequest r;
    r.problem = &p;
    r.out_dir = out;
    r.progress = &progress;
    const concord::problems::SimulateOutcome o = (*sim)(r);
    std::cout << o.text << '\n' << o.summary.dump(2) << '\n';
    return o.exit_code;
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
