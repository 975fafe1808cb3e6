#pragma once
// The online controllers of Chapters 3–5 as a validated scenario file sets
// them up: one reader of each `controller` section, used by the chapter's
// simulator (chapterN_scenario.cc) and by the Python door (python/src), so a
// controller stepped from Python is the one `concord simulate` runs.
//
// Each throws InputError (naming the field) for a value the schema lets
// through but the controller refuses.

#include <vector>

#include "concord/online/adaptive_backstepping_network.h"
#include "concord/online/nussbaum_mimo_controller.h"
#include "concord/online/rbfnn_fault_tolerant_controller.h"
#include "concord/problems/problem.h"

namespace concord::problems {

// Chapter 3 (controller kind adaptive_backstepping_event_triggered): the
// options shared by every agent (sign(b_i) still +1) ...
online::AdaptiveBacksteppingOptions Ch3ControllerOptions(const Problem& p);
// ... and each agent's full setup: those options with its sign(b_i), its
// regressor φ_i (by model.kind: manipulator or strict_feedback_3rd_example),
// plant, hysteresis (3.2) and x_i(0).
std::vector<online::BacksteppingAgentSetup> Ch3AgentSetups(const Problem& p);

// Chapter 4 (rbfnn_fault_tolerant): the options every agent's controller uses.
online::RbfnnFaultTolerantControllerOptions Ch4ControllerOptions(const Problem& p);

// Chapter 5 (nussbaum_mimo): whether the agents are case 2's non-square ones
// (l = 3 inputs and the known factor g_p1), and the options every agent uses.
bool Ch5IsCase2(const Problem& p);
online::NussbaumMimoControllerOptions Ch5ControllerOptions(const Problem& p);

}  // namespace concord::problems
