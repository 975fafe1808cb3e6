#include "concord/problems/report_value.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "concord/problems/results_writer.h"

namespace concord::problems {

namespace {

std::string NumberText(const nlohmann::json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  const double x = v.get<double>();
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

bool IsNumberList(const nlohmann::json& v) {
  return v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_number(); });
}

bool IsMatrix(const nlohmann::json& v) {
  if (!v.is_array() || v.empty() || !IsNumberList(v.front())) return false;
  const size_t cols = v.front().size();
  return std::all_of(v.begin(), v.end(), [&](const auto& r) { return IsNumberList(r) && r.size() == cols; });
}

constexpr size_t kShortList = 24;

}  // namespace

std::string ValueText(const nlohmann::json& v) {
  if (v.is_null()) return "—";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number()) return NumberText(v);
  if (v.is_string()) return v.get<std::string>();
  if (IsMatrix(v) && v.size() * v.front().size() <= kShortList) {
    std::string out = "[";
    for (size_t r = 0; r < v.size(); ++r) {
      if (r > 0) out += "; ";
      for (size_t c = 0; c < v[r].size(); ++c) {
        if (c > 0) out += ' ';
        out += NumberText(v[r][c]);
      }
    }
    return out + "]";
  }
  if (IsMatrix(v)) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& row : v)
      for (const auto& e : row) lo = std::min(lo, e.get<double>()), hi = std::max(hi, e.get<double>());
    return std::to_string(v.size()) + "×" + std::to_string(v.front().size()) + " matrix, entries from " +
           NumberText(lo) + " to " + NumberText(hi);
  }
  if (IsNumberList(v)) {
    if (v.size() <= kShortList) {
      std::string out = "[";
      for (size_t i = 0; i < v.size(); ++i) {
        if (i > 0) out += ' ';
        out += NumberText(v[i]);
      }
      return out + "]";
    }
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& e : v) lo = std::min(lo, e.get<double>()), hi = std::max(hi, e.get<double>());
    return std::to_string(v.size()) + " numbers from " + NumberText(lo) + " to " + NumberText(hi);
  }
  std::string text = v.dump();
  if (text.size() > 160) text = text.substr(0, 157) + "…";
  return text;
}

std::string ValueHtml(const nlohmann::json& v) {
  if (IsMatrix(v) && v.size() <= 12 && v.front().size() <= 12) {
    std::string out = "<table class=\"matrix\">";
    for (const auto& row : v) {
      out += "<tr>";
      for (const auto& e : row) out += "<td>" + HtmlEscape(NumberText(e)) + "</td>";
      out += "</tr>";
    }
    return out + "</table>";
  }
  return HtmlEscape(ValueText(v));
}

}  // namespace concord::problems
