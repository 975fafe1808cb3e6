#include "concord/problems/riccati_case.h"

#include <nlohmann/json.hpp>

#include "concord/io/input_error.h"
#include "concord/io/input_file.h"
#include "concord/io/input_limits.h"
#include "concord/problems/problem_loader.h"
#include "internal/set_path.h"

namespace concord::problems {
namespace {

using nlohmann::json;

const char* const kSettable[] = {"kind", "A", "B", "Q", "R", "S", "E", "n", "m"};

std::string Brief(const json& v) {
  std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

std::string Indexed(const std::string& key, size_t i) { return key + "[" + std::to_string(i) + "]"; }

[[noreturn]] void Refuse(const std::string& source, const std::string& field, const std::string& what) {
  throw io::InputError::At(field, source + ": field '" + field + "': " + what);
}

bool IsComplexNumber(const json& j) { return j.is_object() && j.contains("re") && j.contains("im") && j.size() == 2; }

Eigen::MatrixXd ReadMatrix(const json& doc, const std::string& key, const std::string& source) {
  const json& j = doc.at(key);
  if (IsComplexNumber(j)) Refuse(source, key, "complex matrices are not supported");
  if (!j.is_array() || j.empty() || !j[0].is_array())
    Refuse(source, key, "expects a non-empty list of rows (a list of lists of numbers), got " + Brief(j));
  const size_t rows = j.size(), cols = j[0].size();
  if (cols == 0) Refuse(source, Indexed(key, 0), "expects a non-empty row");
  Eigen::MatrixXd M(rows, cols);
  for (size_t i = 0; i < rows; ++i) {
    const std::string row = Indexed(key, i);
    if (!j[i].is_array() || j[i].size() != cols)
      Refuse(source, row,
             "has " + (j[i].is_array() ? std::to_string(j[i].size()) + " entries" : Brief(j[i])) + ", row 0 has " +
                 std::to_string(cols));
    for (size_t k = 0; k < cols; ++k) {
      const json& e = j[i][k];
      if (IsComplexNumber(e)) Refuse(source, Indexed(row, k), "complex matrices are not supported");
      if (!e.is_number()) Refuse(source, Indexed(row, k), "expects a number, got " + Brief(e));
      M(i, k) = e.get<double>();
    }
  }
  return M;
}

void ExpectSize(const Eigen::MatrixXd& M, const std::string& key, Eigen::Index rows, Eigen::Index cols,
                const char* size_text, const std::string& source) {
  if (M.rows() == rows && M.cols() == cols) return;
  Refuse(source, key,
         "expects " + key + " of size " + size_text + " = " + std::to_string(rows) + "×" + std::to_string(cols) +
             " (n from A, m from B), got " + std::to_string(M.rows()) + "×" + std::to_string(M.cols()));
}

void ApplySet(json& doc, const std::string& text, const std::string& source) {
  const SetOverride o = ParseSetOverride(text);
  const std::vector<internal::SetPathToken> tokens = internal::ParseSetPath(o.path, o.text);
  bool known = false;
  for (const char* k : kSettable) known = known || tokens.front().key == k;
  if (!known || tokens.size() > 3) {
    std::string list;
    for (const char* k : kSettable) list += (list.empty() ? "" : ", ") + std::string(k);
    throw io::InputError::At(o.path, "--set " + o.text + ": unknown field '" + o.path + "' of " + source +
                                         " (settable: " + list + ", and matrix entries such as A[0][1])");
  }
  json value = internal::SetValueAsJson(o.value, o.path, o.text);
  json* cur = &doc;
  std::string walked;
  for (size_t t = 0; t < tokens.size(); ++t) {
    const internal::SetPathToken& tok = tokens[t];
    const bool last = t + 1 == tokens.size();
    if (tok.key.empty()) {
      if (!cur->is_array() || tok.index >= cur->size())
        throw io::InputError::At(
            o.path, "--set " + o.text + ": " + walked + " has no entry " + std::to_string(tok.index) + " in " + source);
      walked = Indexed(walked, tok.index);
      cur = &(*cur)[tok.index];
    } else {
      if (t > 0)
        throw io::InputError::At(o.path, "--set " + o.text + ": " + walked + " has no fields (it is a matrix)");
      walked = tok.key;
      if (last && value.is_null()) {
        cur->erase(tok.key);
        return;
      }
      cur = &(*cur)[tok.key];
    }
    if (last) *cur = std::move(value);
  }
}

}  // namespace

RiccatiCase ParseRiccatiCase(std::string_view text, const std::vector<std::string>& sets, const std::string& source) {
  io::CheckText(text, source);
  const io::NestingScan nesting = io::ScanJsonNesting(text, io::kMaxNestingDepth);
  if (nesting.line_over_limit > 0) {
    const std::string where = source + ":" + std::to_string(nesting.line_over_limit);
    throw io::InputError::At(where, where + ": arrays and objects nested more than " +
                                        std::to_string(io::kMaxNestingDepth) +
                                        " deep (the limit io::kMaxNestingDepth)");
  }
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    // nlohmann's out_of_range.406: a number too large for a double.
    throw io::InputError::At(
        source, source + (e.id == 406 ? ": a number is too large for a double: " : ": not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) throw io::InputError::At(source, source + ": expects a JSON object, got " + Brief(doc));
  for (const std::string& s : sets) ApplySet(doc, s, source);
  for (const char* key : {"kind", "A", "B", "Q", "R"})
    if (!doc.contains(key))
      throw io::InputError::At(key, source + ": missing field '" + std::string(key) + "' (required)");
  if (!doc["kind"].is_string() || (doc["kind"] != "care" && doc["kind"] != "dare"))
    Refuse(source, "kind", "expects \"care\" or \"dare\", got " + Brief(doc["kind"]));
  RiccatiCase c;
  c.discrete = doc["kind"] == "dare";
  c.A = ReadMatrix(doc, "A", source);
  c.B = ReadMatrix(doc, "B", source);
  c.Q = ReadMatrix(doc, "Q", source);
  c.R = ReadMatrix(doc, "R", source);
  if (doc.contains("S") && !doc["S"].is_null()) c.S = ReadMatrix(doc, "S", source);
  if (doc.contains("E") && !doc["E"].is_null()) c.E = ReadMatrix(doc, "E", source);
  const Eigen::Index n = c.A.rows(), m = c.B.cols();
  ExpectSize(c.A, "A", n, n, "n×n", source);
  ExpectSize(c.B, "B", n, m, "n×m", source);
  ExpectSize(c.Q, "Q", n, n, "n×n", source);
  ExpectSize(c.R, "R", m, m, "m×m", source);
  if (c.S.size() > 0) ExpectSize(c.S, "S", n, m, "n×m", source);
  if (c.E.size() > 0) ExpectSize(c.E, "E", n, n, "n×n", source);
  for (const auto& [key, value] : {std::pair<const char*, Eigen::Index>{"n", n}, {"m", m}}) {
    if (!doc.contains(key)) continue;
    if (!doc[key].is_number_integer() || doc[key].get<long long>() != value)
      Refuse(source, key,
             std::string("'") + key + "' = " + Brief(doc[key]) + " disagrees with the matrices (" +
                 std::to_string(value) + ")");
  }
  return c;
}

RiccatiCase ReadRiccatiCaseFile(const std::string& path, const std::vector<std::string>& sets) {
  return ParseRiccatiCase(io::ReadInputFile(path, "Riccati file"), sets, path);
}

}  // namespace concord::problems
