#pragma once
// What a validated problem holds (`concord inspect`): agents, sizes, kinds,
// graph checks and spectra.

#include <nlohmann/json.hpp>
#include <string>

#include "concord/problems/problem.h"

namespace concord::problems {

// JSON facts: "name", "chapter", "agents", "state_dim", "input_dim",
// "model_kind", "controller_kind", "graph_kind", "directed", "has_leader",
// "steps", "step_s", "horizon_s", "checks" {connected, strongly_connected,
// spanning_tree, spanning_tree_from_leader}, "laplacian_eigenvalues" (list of
// [re, im] sorted by real part, then imaginary part) and, with a leader,
// "pinned_laplacian_eigenvalues" (eigenvalues of L + B, same form).
nlohmann::json InspectProblem(const Problem& problem);

// The same facts as readable lines.
std::string InspectText(const nlohmann::json& facts);

// Eigenvalues as a list of [re, im]; entries with |x| < 1e-12·scale print as 0.
nlohmann::json EigenvaluesToJson(const Eigen::Ref<const Eigen::VectorXcd>& eigenvalues);

}  // namespace concord::problems
