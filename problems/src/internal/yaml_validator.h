#pragma once
// Schema-driven validation of a parsed YAML tree into nlohmann::json
// (private to concord_problems). Every failure throws InputError with
// "SOURCE:LINE: PATH: RULE, got VALUE".

#include <yaml-cpp/yaml.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/input_error.h"
#include "concord/problems/schema.h"

namespace concord::problems::internal {

struct BoundDim {
  int value = 0;
  std::string path;  // field that bound it
};

struct ValidationContext {
  std::string source;                    // file name for messages
  std::map<std::string, BoundDim> dims;  // size symbols bound so far
  std::vector<std::string> set_paths;    // paths overridden with --set (for "from --set")
  std::vector<std::string> set_texts;
};

// Throws InputError "SOURCE:LINE: PATH: RULE[, got VALUE]". `node` gives the
// line (may be an invalid/null node: then no line).
[[noreturn]] void Fail(const ValidationContext& ctx, const YAML::Node& node, const std::string& path,
                       const std::string& rule, const std::string& got = "");
// A short flow rendering of a node for messages (≤ 60 characters).
std::string Render(const YAML::Node& node);
// A number for messages (%.6g).
std::string NumberText(double v);
// A node's tag as written: "!!str" for tag:yaml.org,2002:str.
std::string TagText(const YAML::Node& node);
// "sequence", "map", "number 1.5", "string \"x\"", "null".
std::string Describe(const YAML::Node& node);

// Rejects repeated keys in every mapping of the tree.
void CheckDuplicateKeys(const ValidationContext& ctx, const YAML::Node& node, const std::string& path);

// Child of a mapping by key (an invalid node when absent).
YAML::Node Child(const YAML::Node& map, const std::string& key);

nlohmann::json ValidateField(ValidationContext& ctx, const YAML::Node& node, const Field& field,
                             const std::string& path);
nlohmann::json ValidateMap(ValidationContext& ctx, const YAML::Node& node, const Schema& schema,
                           const std::string& path);

// Binds or checks a size symbol; on mismatch fails with `what` ("numbers", "rows", …).
void CheckDim(ValidationContext& ctx, const YAML::Node& node, const Dim& dim, int actual, const std::string& path,
              const std::string& what);

std::string JoinPath(const std::string& parent, const std::string& name);
std::string IndexPath(const std::string& parent, size_t index);

}  // namespace concord::problems::internal
