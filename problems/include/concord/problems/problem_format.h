#pragma once
// The field reference of docs/problem_format.md, generated from the schemas
// (the single source of truth). `concord inspect --format-reference` prints
// it; a test checks that the committed document contains it verbatim.

#include <string>

namespace concord::problems {

// Markdown: the common top-level sections, then every registered model kind
// and controller kind (with its design section).
std::string ProblemFormatReference();

}  // namespace concord::problems
