#pragma once
// How a number of the report is shown: a key number names what it is and the
// thesis equation it belongs to, and is found in the run's data by a path
// (claim_verdict.h FindAtPath: design.…, simulation.…, inspect.…); a value is
// written as HTML the way a reader expects it — a matrix as a matrix, a
// number to four significant digits, yes/no for a bool.

#include <nlohmann/json.hpp>
#include <string>

namespace concord::problems {

struct KeyNumber {
  std::string label;      // e.g. "K, the selected gain"
  std::string equation;   // e.g. "(2.28)", or ""
  std::string path;       // e.g. "design.selected.K"
  bool headline = false;  // also shown in the top page's table
};

// A number: 4 significant digits (integers in full); a list of lists of
// numbers: a bracketed matrix (<table class="matrix">); a list of numbers: a
// row vector when short (≤ 24 entries), else its length, minimum and maximum;
// a bool: yes / no; null: "—"; a string: the text; anything else: compact
// JSON, shortened. Always escaped.
std::string ValueHtml(const nlohmann::json& value);
// The same in one line of plain text (for table cells and titles): matrices
// as [a b; c d].
std::string ValueText(const nlohmann::json& value);

}  // namespace concord::problems
