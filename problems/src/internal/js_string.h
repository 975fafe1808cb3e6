#pragma once
// Text as a JavaScript string literal for the report's data scripts
// (plot_explorer, swarm_animation): quotes and backslashes escaped, '<'
// written as \u003c so that no "</script>" can close the script, control
// characters dropped.

#include <string>

namespace concord::problems::internal {

std::string JsString(const std::string& text);

}  // namespace concord::problems::internal
