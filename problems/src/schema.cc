#include "concord/problems/schema.h"

#include <cmath>
#include <sstream>

namespace concord::problems {

std::string FieldTypeName(FieldType type) {
  switch (type) {
    case FieldType::kNumber:
      return "number";
    case FieldType::kInt:
      return "int";
    case FieldType::kBool:
      return "bool";
    case FieldType::kString:
      return "string";
    case FieldType::kVector:
      return "vector";
    case FieldType::kMatrix:
      return "matrix";
    case FieldType::kList:
      return "list";
    case FieldType::kMap:
      return "map";
  }
  return "?";
}

std::string Dim::ToString() const {
  if (!symbol.empty()) return symbol;
  if (fixed >= 0) return std::to_string(fixed);
  return "any";
}

namespace {
std::string NumberText(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

std::string Field::TypeText() const {
  switch (type) {
    case FieldType::kVector:
      return "vector(" + rows.ToString() + ")";
    case FieldType::kMatrix:
      return "matrix(" + rows.ToString() + "×" + cols.ToString() + ")";
    case FieldType::kList: {
      std::string e = element ? element->TypeText() : "any";
      return rows.any() ? "list of " + e : "list(" + rows.ToString() + ") of " + e;
    }
    default:
      return FieldTypeName(type);
  }
}

std::string Field::RuleText() const {
  std::vector<std::string> rules;
  const bool numeric =
      type == FieldType::kNumber || type == FieldType::kInt || type == FieldType::kVector || type == FieldType::kMatrix;
  if (numeric) {
    std::string prefix = (type == FieldType::kVector || type == FieldType::kMatrix) ? "entries " : "";
    if (std::isfinite(minimum) && std::isfinite(maximum)) {
      rules.push_back(prefix + "in " + std::string(minimum_exclusive ? "(" : "[") + NumberText(minimum) + ", " +
                      NumberText(maximum) + (maximum_exclusive ? ")" : "]"));
    } else if (std::isfinite(minimum)) {
      rules.push_back(prefix + (minimum_exclusive ? "> " : "≥ ") + NumberText(minimum));
    } else if (std::isfinite(maximum)) {
      rules.push_back(prefix + (maximum_exclusive ? "< " : "≤ ") + NumberText(maximum));
    }
    if (type == FieldType::kNumber || type == FieldType::kVector || type == FieldType::kMatrix)
      rules.push_back("finite");
  }
  if (symmetric) rules.push_back("symmetric");
  if (!choices.empty()) {
    std::string c = "one of: ";
    for (size_t i = 0; i < choices.size(); ++i) c += (i ? ", " : "") + choices[i];
    rules.push_back(c);
  }
  std::string out;
  for (size_t i = 0; i < rules.size(); ++i) out += (i ? "; " : "") + rules[i];
  return out;
}

std::string Field::DefaultText() const {
  if (required) return "";
  if (!default_doc.empty()) return default_doc;
  if (default_value.is_null()) return "absent";
  return default_value.dump();
}

Field& Schema::Add(Field field) {
  for (Field& f : fields_) {
    if (f.name == field.name) {
      f = std::move(field);
      return f;
    }
  }
  fields_.push_back(std::move(field));
  return fields_.back();
}

namespace {
Field Make(const std::string& name, FieldType type, const std::string& doc) {
  Field f;
  f.name = name;
  f.type = type;
  f.doc = doc;
  return f;
}
}  // namespace

Field& Schema::Number(const std::string& name, const std::string& doc) {
  return Add(Make(name, FieldType::kNumber, doc));
}
Field& Schema::Int(const std::string& name, const std::string& doc) { return Add(Make(name, FieldType::kInt, doc)); }
Field& Schema::Bool(const std::string& name, const std::string& doc) { return Add(Make(name, FieldType::kBool, doc)); }
Field& Schema::String(const std::string& name, const std::string& doc) {
  return Add(Make(name, FieldType::kString, doc));
}
Field& Schema::Vector(const std::string& name, Dim length, const std::string& doc) {
  Field f = Make(name, FieldType::kVector, doc);
  f.rows = std::move(length);
  return Add(std::move(f));
}
Field& Schema::Matrix(const std::string& name, Dim rows, Dim cols, const std::string& doc) {
  Field f = Make(name, FieldType::kMatrix, doc);
  f.rows = std::move(rows);
  f.cols = std::move(cols);
  return Add(std::move(f));
}
Field& Schema::Map(const std::string& name, Schema children, const std::string& doc) {
  Field f = Make(name, FieldType::kMap, doc);
  f.children = std::make_shared<const Schema>(std::move(children));
  return Add(std::move(f));
}
Field& Schema::List(const std::string& name, Field element, const std::string& doc) {
  Field f = Make(name, FieldType::kList, doc);
  f.element = std::make_shared<const Field>(std::move(element));
  return Add(std::move(f));
}
Field& Schema::ListOfMaps(const std::string& name, Schema element, const std::string& doc) {
  return List(name, MapElement(std::move(element)), doc);
}

const Field* Schema::Find(const std::string& name) const {
  for (const Field& f : fields_)
    if (f.name == name) return &f;
  return nullptr;
}

void Schema::Merge(const Schema& other) {
  for (const Field& f : other.fields()) Add(f);
}

Field NumberElement() { return Make("", FieldType::kNumber, ""); }
Field VectorElement(Dim length) {
  Field f = Make("", FieldType::kVector, "");
  f.rows = std::move(length);
  return f;
}
Field MapElement(Schema fields) {
  Field f = Make("", FieldType::kMap, "");
  f.children = std::make_shared<const Schema>(std::move(fields));
  return f;
}

}  // namespace concord::problems

namespace concord::problems {
Schema SinusoidSignalSchema(Dim length, const std::string& what) {
  Schema s(what + ": s_k(t) = offset_k + amplitude_k·sin(frequency_rad_s_k·t + phase_rad_k)");
  s.Vector("offset", length, "constant part of " + what).Required();
  s.Vector("amplitude", length, "amplitude of the sinusoid").DefaultDoc("zeros");
  s.Vector("frequency_rad_s", length, "angular frequency, rad/s").DefaultDoc("zeros");
  s.Vector("phase_rad", length, "phase, rad (π/2 turns sin into cos)").DefaultDoc("zeros");
  return s;
}
}  // namespace concord::problems
