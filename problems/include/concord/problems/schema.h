#pragma once
// Declarative schema of a problem-file section: the single source of truth
// for validation (problem_loader.h) and for docs/problem_format.md
// (problem_format.h). A schema is an ordered list of fields; each field has
// a name, a type, required/optional with a documented default, rules
// (range, choices, symmetry, sizes) and a one-line doc.
//
// Sizes of vectors and matrices are fixed numbers, "any", or symbols ("n",
// "m", "N") bound on first use anywhere in the problem file and checked on
// every later use: `A: matrix(n×n)` binds n, `agents[i].x0: vector(n)` is
// then checked against it. "N" is bound to the number of agents.

#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace concord::problems {

enum class FieldType { kNumber, kInt, kBool, kString, kVector, kMatrix, kList, kMap };

// "number", "int", …, as used in messages and in the docs.
std::string FieldTypeName(FieldType type);

// A size: fixed (≥ 0), any (fixed = -1 and no symbol), or a symbol.
struct Dim {
  int fixed = -1;
  std::string symbol;
  Dim() = default;
  Dim(int n) : fixed(n) {}  // NOLINT(google-explicit-constructor)
  // "any" means any size; other text is a size symbol.
  Dim(const char* s) : symbol(std::string(s) == "any" ? "" : s) {}  // NOLINT(google-explicit-constructor)
  bool any() const { return fixed < 0 && symbol.empty(); }
  std::string ToString() const;  // "2", "n", "any"
};

class Schema;

struct Field {
  std::string name;
  FieldType type = FieldType::kNumber;
  bool required = false;
  // Value used when an optional field is absent (null: the field stays
  // absent from the validated tree and "absent" has a documented meaning).
  nlohmann::json default_value;
  std::string default_doc;  // how the default is described when it is not a plain value
  std::string doc;          // one line: meaning, unit, equation number

  // kVector: rows = length. kMatrix: rows × cols. kList: rows = length (usually any).
  Dim rows, cols;
  // Numbers (and the entries of vectors/matrices): minimum / maximum.
  double minimum = -std::numeric_limits<double>::infinity();
  double maximum = std::numeric_limits<double>::infinity();
  bool minimum_exclusive = false;
  bool maximum_exclusive = false;
  bool symmetric = false;                  // kMatrix: must equal its transpose (to 1e-12 relative)
  std::vector<std::string> choices;        // kString: allowed values (empty: any string)
  std::shared_ptr<const Schema> children;  // kMap: its fields
  std::shared_ptr<const Field> element;    // kList: every element

  // Fluent setters for schema definitions.
  Field& Required() {
    required = true;
    return *this;
  }
  Field& Default(nlohmann::json value) {
    default_value = std::move(value);
    return *this;
  }
  Field& DefaultDoc(std::string text) {
    default_doc = std::move(text);
    return *this;
  }
  Field& Min(double v, bool exclusive = false) {
    minimum = v;
    minimum_exclusive = exclusive;
    return *this;
  }
  Field& Max(double v, bool exclusive = false) {
    maximum = v;
    maximum_exclusive = exclusive;
    return *this;
  }
  Field& Positive() { return Min(0.0, true); }
  Field& NonNegative() { return Min(0.0, false); }
  Field& Symmetric() {
    symmetric = true;
    return *this;
  }
  Field& Choices(std::vector<std::string> c) {
    choices = std::move(c);
    return *this;
  }

  // "number", "vector(n)", "matrix(n×m)", "list of map", …
  std::string TypeText() const;
  // The rule as text for the docs: "> 0", "one of: a, b", "symmetric", …
  std::string RuleText() const;
  // The default as text for the docs ("" when required).
  std::string DefaultText() const;
};

class Schema {
 public:
  Schema() = default;
  explicit Schema(std::string doc) : doc_(std::move(doc)) {}

  Field& Number(const std::string& name, const std::string& doc);
  Field& Int(const std::string& name, const std::string& doc);
  Field& Bool(const std::string& name, const std::string& doc);
  Field& String(const std::string& name, const std::string& doc);
  Field& Vector(const std::string& name, Dim length, const std::string& doc);
  Field& Matrix(const std::string& name, Dim rows, Dim cols, const std::string& doc);
  Field& Map(const std::string& name, Schema children, const std::string& doc);
  // A list whose elements are `element` (its name is ignored).
  Field& List(const std::string& name, Field element, const std::string& doc);
  // A list of maps with the given fields.
  Field& ListOfMaps(const std::string& name, Schema element, const std::string& doc);
  Field& Add(Field field);

  const std::vector<Field>& fields() const { return fields_; }
  const Field* Find(const std::string& name) const;
  const std::string& doc() const { return doc_; }
  // Fields of `other` appended (a name already present is replaced).
  void Merge(const Schema& other);

 private:
  std::string doc_;
  std::vector<Field> fields_;
};

// Element descriptions for List().
Field NumberElement();
Field VectorElement(Dim length);
Field MapElement(Schema fields);

}  // namespace concord::problems

namespace concord::problems {
// Schema of a sinusoid signal map (problem.h SinusoidSignal): `offset`
// required, `amplitude`, `frequency_rad_s`, `phase_rad` optional (zeros),
// all vectors of `length`.
Schema SinusoidSignalSchema(Dim length, const std::string& what);
}  // namespace concord::problems
