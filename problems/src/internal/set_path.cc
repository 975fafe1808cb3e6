#include "internal/set_path.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "concord/io/input_error.h"
#include "internal/yaml_budget.h"
#include "internal/yaml_validator.h"

namespace concord::problems::internal {

using io::InputError;

std::vector<SetPathToken> ParseSetPath(const std::string& path, const std::string& text) {
  std::vector<SetPathToken> tokens;
  size_t i = 0;
  auto bad = [&](const std::string& why) {
    throw InputError::At(path, "--set " + text + ": malformed path '" + path + "' (" + why +
                                   "; expected dot-separated names with [i] indices, e.g. agents[2].x0)");
  };
  if (path.empty()) bad("empty");
  while (i < path.size()) {
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) bad("unclosed or empty [");
      const std::string num = path.substr(i + 1, close - i - 1);
      for (char c : num)
        if (c < '0' || c > '9') bad("index '" + num + "' is not a non-negative integer");
      if (tokens.empty()) bad("an index needs a name before it");
      // No list of a problem holds more entries than a file can: nine digits suffice.
      if (num.size() > 9) bad("index '" + num + "' is too large");
      tokens.push_back({"", static_cast<size_t>(std::stoul(num))});
      i = close + 1;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) bad("ends with '.'");
      }
    } else {
      size_t end = i;
      while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
      const std::string key = path.substr(i, end - i);
      if (key.empty()) bad("empty name");
      tokens.push_back({key, 0});
      i = end;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) bad("ends with '.'");
      }
    }
  }
  return tokens;
}

namespace {

nlohmann::json ToJson(const YAML::Node& node, const std::string& source, const std::string& path) {
  if (!node.IsDefined() || node.IsNull()) return nullptr;
  if (node.IsSequence()) {
    nlohmann::json out = nlohmann::json::array();
    for (size_t i = 0; i < node.size(); ++i) out.push_back(ToJson(node[i], source, path));
    return out;
  }
  if (node.IsMap()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = node.begin(); it != node.end(); ++it) out[it->first.Scalar()] = ToJson(it->second, source, path);
    return out;
  }
  const std::string& s = node.Scalar();
  if (node.Tag() != "?") return s;  // quoted (or !!str): a string
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(s.c_str(), &end, 10);
  if (!s.empty() && end == s.c_str() + s.size() && errno != ERANGE) return i;
  const double d = std::strtod(s.c_str(), &end);
  if (!s.empty() && end == s.c_str() + s.size()) {
    if (!std::isfinite(d)) throw InputError::At(path, source + ": must be a finite number, got " + s);
    return d;
  }
  return s;
}

}  // namespace

nlohmann::json SetValueAsJson(const std::string& value, const std::string& path, const std::string& text) {
  const std::string source = "--set " + text;
  CheckYamlBudget(value, source, path);
  YAML::Node node;
  try {
    node = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError::At(path, source + ": value is not valid YAML flow: " + e.msg);
  }
  ValidationContext ctx;
  ctx.source = source;
  CheckDuplicateKeys(ctx, node, path);
  return ToJson(node, source, path);
}

}  // namespace concord::problems::internal
