#pragma once
// The `--set path=value` of every sub-command (private to concord_problems):
// the path's tokens, and the value, parsed as YAML flow, as JSON for the
// readers whose files are JSON (`concord riccati`).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace concord::problems::internal {

struct SetPathToken {
  std::string key;  // empty for an index
  size_t index = 0;
};

// "agents[2].x0" → {agents}, {[2]}, {x0}. Throws InputError (field: the path)
// when it is malformed; `text` is the whole --set as given, for the message.
std::vector<SetPathToken> ParseSetPath(const std::string& path, const std::string& text);

// The value parsed as YAML flow (checked as a problem file's text is:
// io::CheckText, the nesting and alias limits, no tags, no repeated keys)
// and converted to JSON: plain scalars become integers, numbers, true/false
// or null where they read as one (a number must be finite), strings
// otherwise; quoted scalars stay strings. Throws InputError (field: `path`).
nlohmann::json SetValueAsJson(const std::string& value, const std::string& path, const std::string& text);

}  // namespace concord::problems::internal
