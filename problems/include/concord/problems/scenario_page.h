#pragma once
// The report pages of `concord reproduce` (reproduce.h): one page per
// scenario, DIR/<name>/index.html, that opens with the answer —
//   1. the verdicts on the thesis' claims (claim_verdict.h): the printed value
//      beside Concord's, the verdict and its evidence;
//   2. the figures (and, when the run wrote one, the swarm animation,
//      swarm_animation.h);
//   3. the key numbers, formatted (matrices as matrices, with names and
//      equation numbers);
//   4. the runs' one-line results and notes, with links to the files;
//   5. the raw metrics, collapsed in <details>;
// and the top page DIR/index.html: a table of every scenario with its
// verdict and headline numbers, linking to its page.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/claim_verdict.h"
#include "concord/problems/report_value.h"

namespace concord::problems {

// One section of a scenario's report (design, simulation, a chapter section).
struct PageSection {
  std::string title;
  std::string status;
  std::string message;
  std::string html;                  // already escaped
  nlohmann::json metrics;            // raw, shown collapsed
  std::vector<std::string> figures;  // relative to the scenario folder
  std::vector<std::string> links;    // relative to the scenario folder
};

struct ScenarioPage {
  std::string name;
  std::string title;  // e.g. "Chapter 6: LQR consensus with ZBF-QP safety"
  std::string description;
  std::string facts;  // one line: file, agents, model, steps
  std::vector<ClaimVerdict> verdicts;
  std::vector<std::pair<KeyNumber, nlohmann::json>> key_numbers;  // with their values (null when absent)
  std::vector<PageSection> sections;
  std::vector<std::string> animations;  // data scripts relative to the scenario folder (player beside each)
  // figure → its .plot.js (relative to the scenario folder), for the figures
  // the explorer can zoom; the explorer is plot_explorer.js one folder up (reproduce writes it).
  std::map<std::string, std::string> plot_data;
  nlohmann::json graph;  // the graph facts, shown collapsed
};

// DIR/<name>/index.html.
std::string RenderScenarioPage(const ScenarioPage& page);

// One row of the top page.
struct IndexRow {
  std::string name;
  std::string link;  // "<name>/index.html", or "" when there is no page
  int chapter = 0;
  std::string method;
  int agents = 0;
  std::string verdict;  // ScenarioVerdictWord, or "invalid" / "interrupted"
  std::vector<ClaimVerdict> verdicts;
  std::vector<std::pair<KeyNumber, nlohmann::json>> headline;
  std::string run;  // e.g. "ok", "simulation: no_definite_answer", an error
};

// DIR/index.html. `summary_line` says what ran.
std::string RenderIndexPage(const std::vector<IndexRow>& rows, const std::string& summary_line,
                            const std::string& problems_dir);

// The style both pages share.
std::string ReportStyle();

}  // namespace concord::problems
