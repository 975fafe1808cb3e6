#pragma once
// A YAML text checked before it is loaded (private to concord_problems): a
// pass over the parser's events, with no tree built, that refuses nesting
// deeper than io::kMaxNestingDepth and a document whose nodes, with every
// alias expanded, exceed io::kMaxYamlNodes (aliases of aliases grow
// exponentially, and the validator walks the expanded tree), an alias inside
// the node it names (a tree that contains itself), and the text's
// bytes (NUL, control bytes, invalid UTF-8; io::CheckText). Throws
// InputError naming the limit and the line.

#include <string>

namespace concord::problems::internal {

// `field`, when given (a --set path), is the refusal's field; else "SOURCE:LINE".
void CheckYamlBudget(const std::string& text, const std::string& source, const std::string& field = "");

}  // namespace concord::problems::internal
