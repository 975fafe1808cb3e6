#pragma once
// Loading and validating problem files (docs/problem_format.md).
//
// The file is YAML (JSON is accepted: it is YAML). Every `--set path=value`
// override is applied to the parsed tree before validation. Validation is
// driven by the schemas (schema.h): the common top-level schema, the agent
// model kind's parameter schema and the controller kind's `controller` and
// `design` schemas (scenario_registry.h). Every violation throws InputError
// with one line "FILE:LINE: PATH: RULE, got VALUE", e.g.
//   thesis_ch2.yaml:31: agents[2].x0: expected 2 numbers (n = 2, from model.A), got 3: [0.1, 0.2, 0.3]

#include <string>
#include <vector>

#include "concord/problems/input_error.h"
#include "concord/problems/problem.h"
#include "concord/problems/schema.h"

namespace concord::problems {

// One `--set` override: "agents[2].x0=[0.1, 0.2]" → path "agents[2].x0",
// value "[0.1, 0.2]" (parsed as YAML flow). Throws InputError when there is
// no '=' or the path is malformed.
struct SetOverride {
  std::string path;
  std::string value;
  std::string text;  // as given
};
SetOverride ParseSetOverride(const std::string& text);

// Loads, overrides, validates. Throws InputError for bad input, std::runtime_error
// when the file cannot be read.
Problem LoadProblemFile(const std::string& path, const std::vector<std::string>& sets = {});
// Same from text; `source` names it in messages.
Problem LoadProblemString(const std::string& text, const std::vector<std::string>& sets = {},
                          const std::string& source = "<string>");

// The schema of the top level, with `model`, `agents`, `controller` and
// `design` resolved for the given kinds ("" = the kind-independent part only).
Schema ProblemSchema(const std::string& model_kind = "", const std::string& controller_kind = "");

}  // namespace concord::problems
