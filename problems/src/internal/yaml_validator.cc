#include "internal/yaml_validator.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

namespace concord::problems::internal {

std::string JoinPath(const std::string& parent, const std::string& name) {
  return parent.empty() ? name : parent + "." + name;
}
std::string IndexPath(const std::string& parent, size_t index) { return parent + "[" + std::to_string(index) + "]"; }

std::string Render(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  if (node.IsNull()) return "null";
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << node;
  std::string s = e.c_str();
  for (char& c : s)
    if (c == '\n') c = ' ';
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string NumberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string TagText(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  const std::string core = "tag:yaml.org,2002:";
  return tag.rfind(core, 0) == 0 ? "!!" + tag.substr(core.size()) : tag;
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsSequence()) return "a list " + Render(node);
  if (node.IsMap()) return "a map " + Render(node);
  if (node.Tag() == "!") return "the string \"" + node.Scalar() + "\"";
  return "'" + node.Scalar() + "'";
}

namespace {

bool FromSet(const ValidationContext& ctx, const std::string& path, std::string* text) {
  for (size_t i = 0; i < ctx.set_paths.size(); ++i) {
    const std::string& p = ctx.set_paths[i];
    if (path == p || (path.size() > p.size() && path.compare(0, p.size(), p) == 0 &&
                      (path[p.size()] == '.' || path[p.size()] == '['))) {
      *text = ctx.set_texts[i];
      return true;
    }
  }
  return false;
}

}  // namespace

void Fail(const ValidationContext& ctx, const YAML::Node& node, const std::string& path, const std::string& rule,
          const std::string& got) {
  std::string where = ctx.source;
  std::string set_text;
  if (FromSet(ctx, path, &set_text)) {
    where += " (--set " + set_text + ")";
  } else if (node.IsDefined() && node.Mark().line >= 0) {
    where += ":" + std::to_string(node.Mark().line + 1);
  }
  std::string message = where + ": " + (path.empty() ? std::string("top level") : path) + ": " + rule;
  if (!got.empty()) message += ", got " + got;
  throw InputError::At(path.empty() ? where : path, message);
}

YAML::Node Child(const YAML::Node& map, const std::string& key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

bool PlainOrStandardTag(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  if (tag.empty() || tag == "?" || tag == "!") return true;
  if (node.IsMap()) return tag == "tag:yaml.org,2002:map";
  if (node.IsSequence()) return tag == "tag:yaml.org,2002:seq";
  return tag == "tag:yaml.org,2002:str";  // a scalar: numbers and bools take no tag (ParseNumber)
}

void CheckDuplicateKeys(const ValidationContext& ctx, const YAML::Node& node, const std::string& path) {
  if (!PlainOrStandardTag(node))
    Fail(ctx, node, path, "YAML tags are not part of the problem format (write the value plainly)",
         "the tag " + TagText(node));
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) Fail(ctx, it->first, path, "keys must be plain names", Render(it->first));
      const std::string key = it->first.Scalar();
      if (!seen.insert(key).second) {
        Fail(ctx, it->first, JoinPath(path, key), "duplicate key (each key may appear once in a mapping)");
      }
      CheckDuplicateKeys(ctx, it->second, JoinPath(path, key));
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) CheckDuplicateKeys(ctx, node[i], IndexPath(path, i));
  }
}

void CheckDim(ValidationContext& ctx, const YAML::Node& node, const Dim& dim, int actual, const std::string& path,
              const std::string& what) {
  if (dim.fixed >= 0) {
    if (actual != dim.fixed)
      Fail(ctx, node, path, "expected " + std::to_string(dim.fixed) + " " + what, std::to_string(actual));
    return;
  }
  if (dim.symbol.empty()) return;
  auto it = ctx.dims.find(dim.symbol);
  if (it == ctx.dims.end()) {
    ctx.dims[dim.symbol] = BoundDim{actual, path};
    return;
  }
  if (it->second.value != actual) {
    Fail(ctx, node, path,
         "expected " + std::to_string(it->second.value) + " " + what + " (" + dim.symbol + " = " +
             std::to_string(it->second.value) + ", from " + it->second.path + ")",
         std::to_string(actual));
  }
}

namespace {

bool IsSpecialFloat(const std::string& s) {
  std::string t = s;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) t = t.substr(1);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  return t == ".inf" || t == ".nan" || t == "inf" || t == "nan" || t == "infinity";
}

// A plain scalar: no quotes, no tag (`!!str 1.0` is a string, `!!null 1` a null).
void ExpectPlainScalar(ValidationContext& ctx, const YAML::Node& node, const std::string& path, const char* what) {
  if (node.Tag() == "!")
    Fail(ctx, node, path, std::string("expected ") + what + " (not a quoted string)", Describe(node));
  if (node.Tag() != "?")
    Fail(ctx, node, path, std::string("expected ") + what + " written plainly (no YAML tag)",
         "the tag " + TagText(node));
}

double ParseNumber(ValidationContext& ctx, const YAML::Node& node, const Field& field, const std::string& path) {
  if (!node.IsDefined() || node.IsNull()) Fail(ctx, node, path, "expected a number", "null");
  if (!node.IsScalar()) Fail(ctx, node, path, "expected a number", Describe(node));
  const std::string& s = node.Scalar();
  ExpectPlainScalar(ctx, node, path, "a number");
  if (IsSpecialFloat(s)) Fail(ctx, node, path, "must be a finite number (NaN and Inf are not allowed)", s);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) Fail(ctx, node, path, "expected a number", Describe(node));
  // ERANGE with a finite value is an underflow: a subnormal number (or 0), which is the number written.
  if (!std::isfinite(v)) Fail(ctx, node, path, "must be a finite number (too large for a double)", s);
  const bool below = field.minimum_exclusive ? !(v > field.minimum) : !(v >= field.minimum);
  const bool above = field.maximum_exclusive ? !(v < field.maximum) : !(v <= field.maximum);
  if (below || above) {
    std::string rule = field.RuleText();
    const size_t cut = rule.find("; finite");
    if (cut != std::string::npos) rule = rule.substr(0, cut);
    if (rule.rfind("entries ", 0) == 0) rule = rule.substr(8);
    Fail(ctx, node, path, "must be " + rule, s);
  }
  return v;
}

long long ParseInt(ValidationContext& ctx, const YAML::Node& node, const Field& field, const std::string& path) {
  if (!node.IsScalar()) Fail(ctx, node, path, "expected an integer", Describe(node));
  ExpectPlainScalar(ctx, node, path, "an integer");
  const std::string& s = node.Scalar();
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size()) Fail(ctx, node, path, "expected an integer", Describe(node));
  // Every integer field is read as an int.
  if (errno == ERANGE || v > std::numeric_limits<int>::max() || v < std::numeric_limits<int>::min())
    Fail(ctx, node, path, "must be an integer in [-2147483648, 2147483647]", s);
  const double d = static_cast<double>(v);
  const bool below = field.minimum_exclusive ? !(d > field.minimum) : !(d >= field.minimum);
  const bool above = field.maximum_exclusive ? !(d < field.maximum) : !(d <= field.maximum);
  if (below || above) Fail(ctx, node, path, "must be " + field.RuleText(), s);
  return v;
}

std::string TypeRule(const Field& field) { return "expected " + field.TypeText(); }

}  // namespace

nlohmann::json ValidateField(ValidationContext& ctx, const YAML::Node& node, const Field& field,
                             const std::string& path) {
  switch (field.type) {
    case FieldType::kNumber:
      return ParseNumber(ctx, node, field, path);
    case FieldType::kInt:
      return ParseInt(ctx, node, field, path);
    case FieldType::kBool: {
      if (node.IsScalar() && node.Tag() == "?") {
        const std::string& s = node.Scalar();
        if (s == "true" || s == "True" || s == "TRUE") return true;
        if (s == "false" || s == "False" || s == "FALSE") return false;
      }
      Fail(ctx, node, path, "expected true or false", Describe(node));
    }
    case FieldType::kString: {
      if (!node.IsScalar()) Fail(ctx, node, path, "expected a string", Describe(node));
      const std::string& s = node.Scalar();
      if (!field.choices.empty() && std::find(field.choices.begin(), field.choices.end(), s) == field.choices.end()) {
        Fail(ctx, node, path, "must be " + field.RuleText(), "'" + s + "'");
      }
      return s;
    }
    case FieldType::kVector: {
      if (!node.IsSequence()) Fail(ctx, node, path, TypeRule(field) + " (a list of numbers)", Describe(node));
      CheckDim(ctx, node, field.rows, static_cast<int>(node.size()), path, "numbers");
      nlohmann::json out = nlohmann::json::array();
      for (size_t i = 0; i < node.size(); ++i) out.push_back(ParseNumber(ctx, node[i], field, IndexPath(path, i)));
      return out;
    }
    case FieldType::kMatrix: {
      if (!node.IsSequence()) Fail(ctx, node, path, TypeRule(field) + " (a list of rows)", Describe(node));
      const int rows = static_cast<int>(node.size());
      int cols = -1;
      for (size_t i = 0; i < node.size(); ++i) {
        if (!node[i].IsSequence())
          Fail(ctx, node[i], IndexPath(path, i), "expected a row (a list of numbers) of " + TypeRule(field),
               Describe(node[i]));
        const int c = static_cast<int>(node[i].size());
        if (cols >= 0 && c != cols)
          Fail(ctx, node[i], IndexPath(path, i),
               "every row must have the same length (row 0 has " + std::to_string(cols) + " entries)",
               std::to_string(c));
        cols = c;
      }
      if (cols < 0) cols = 0;
      CheckDim(ctx, node, field.rows, rows, path, "rows of " + field.TypeText());
      CheckDim(ctx, node, field.cols, cols, path, "columns of " + field.TypeText());
      nlohmann::json out = nlohmann::json::array();
      std::vector<std::vector<double>> m(rows, std::vector<double>(cols));
      for (int i = 0; i < rows; ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (int j = 0; j < cols; ++j) {
          m[i][j] = ParseNumber(ctx, node[i][j], field, IndexPath(IndexPath(path, i), j));
          row.push_back(m[i][j]);
        }
        out.push_back(row);
      }
      if (field.symmetric) {
        if (rows != cols)
          Fail(ctx, node, path, "must be square and symmetric", std::to_string(rows) + "×" + std::to_string(cols));
        for (int i = 0; i < rows; ++i)
          for (int j = i + 1; j < cols; ++j) {
            const double scale = std::max({1.0, std::abs(m[i][j]), std::abs(m[j][i])});
            if (std::abs(m[i][j] - m[j][i]) > 1e-12 * scale) {
              std::ostringstream got;
              got << "[" << i << "][" << j << "] = " << m[i][j] << " but [" << j << "][" << i << "] = " << m[j][i];
              Fail(ctx, node, path, "must be symmetric", got.str());
            }
          }
      }
      return out;
    }
    case FieldType::kList: {
      if (!node.IsSequence()) Fail(ctx, node, path, TypeRule(field), Describe(node));
      CheckDim(ctx, node, field.rows, static_cast<int>(node.size()), path, "entries");
      nlohmann::json out = nlohmann::json::array();
      for (size_t i = 0; i < node.size(); ++i) {
        const std::string p = IndexPath(path, i);
        if (!node[i].IsDefined() || node[i].IsNull())
          Fail(ctx, node[i], p, "expected " + field.element->TypeText(), "null");
        out.push_back(ValidateField(ctx, node[i], *field.element, p));
      }
      return out;
    }
    case FieldType::kMap:
      return ValidateMap(ctx, node, *field.children, path);
  }
  Fail(ctx, node, path, "unsupported field type");
}

namespace {
bool AllOptional(const Schema& schema) {
  for (const Field& f : schema.fields())
    if (f.required) return false;
  return true;
}
}  // namespace

nlohmann::json ValidateMap(ValidationContext& ctx, const YAML::Node& node, const Schema& schema,
                           const std::string& path) {
  if (!node.IsMap()) Fail(ctx, node, path, "expected a map (key: value lines)", Describe(node));
  nlohmann::json out = nlohmann::json::object();
  for (const Field& field : schema.fields()) {
    const std::string p = JoinPath(path, field.name);
    YAML::Node child = Child(node, field.name);
    if (!child.IsDefined() || child.IsNull()) {
      if (field.required) {
        Fail(ctx, child.IsDefined() ? child : node, p,
             child.IsDefined() ? "required field has no value" : "missing required field (" + field.TypeText() + ")");
      }
      if (!field.default_value.is_null()) {
        out[field.name] = field.default_value;
      } else if (field.type == FieldType::kMap && AllOptional(*field.children)) {
        out[field.name] = ValidateMap(ctx, YAML::Node(YAML::NodeType::Map), *field.children, p);
      }
      continue;
    }
    out[field.name] = ValidateField(ctx, child, field, p);
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (schema.Find(key) == nullptr) {
      std::string known;
      for (const Field& f : schema.fields()) known += (known.empty() ? "" : ", ") + f.name;
      Fail(ctx, it->first, JoinPath(path, key), "unknown field (known here: " + known + ")");
    }
  }
  return out;
}

}  // namespace concord::problems::internal
