#include "concord/models/options_check.h"

#include <charconv>
#include <cmath>

namespace concord::models {

OptionsCheck::OptionsCheck(std::string_view type, std::string* why) : type_(type), why_(why) {}

std::string OptionsCheck::Format(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0.0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

void OptionsCheck::Fail(std::string_view field, std::string_view rule, std::string_view got) {
  ok_ = false;
  if (why_ == nullptr) return;
  std::string text(type_);
  text.append(".").append(field).append(" must ").append(rule).append(", got ").append(got);
  *why_ = std::move(text);
}

OptionsCheck& OptionsCheck::Rule(bool ok, std::string_view field, std::string_view rule, std::string_view got) {
  if (ok_ && !ok) Fail(field, rule, got);
  return *this;
}

OptionsCheck& OptionsCheck::Rule(bool ok, std::string_view field, std::string_view rule, double got) {
  if (ok_ && !ok) Fail(field, rule, Format(got));
  return *this;
}

OptionsCheck& OptionsCheck::Finite(std::string_view field, double value) {
  return Rule(std::isfinite(value), field, "be finite", value);
}

OptionsCheck& OptionsCheck::Positive(std::string_view field, double value) {
  return Rule(std::isfinite(value) && value > 0.0, field, "be finite and > 0", value);
}

OptionsCheck& OptionsCheck::NonNegative(std::string_view field, double value) {
  return Rule(std::isfinite(value) && value >= 0.0, field, "be finite and ≥ 0", value);
}

OptionsCheck& OptionsCheck::PositiveEach(std::string_view field, std::span<const double> values) {
  for (std::size_t k = 0; k < values.size() && ok_; ++k) {
    if (!(std::isfinite(values[k]) && values[k] > 0.0))
      Positive(std::string(field) + "[" + std::to_string(k) + "]", values[k]);
  }
  return *this;
}

OptionsCheck& OptionsCheck::PositiveOrInfinity(std::string_view field, double value) {
  return Rule(value > 0.0, field, "be > 0 (inf for no limit)", value);
}

OptionsCheck& OptionsCheck::InRange(std::string_view field, double value, double lo, bool lo_closed, double hi,
                                    bool hi_closed) {
  const bool above = lo_closed ? value >= lo : value > lo;
  const bool below = hi_closed ? value <= hi : value < hi;
  if (!ok_ || (std::isfinite(value) && above && below)) return *this;
  Fail(field,
       std::string("be in ") + (lo_closed ? "[" : "(") + Format(lo) + ", " + Format(hi) + (hi_closed ? "]" : ")"),
       Format(value));
  return *this;
}

OptionsCheck& OptionsCheck::AtLeast(std::string_view field, double value, double bound, bool strict) {
  if (!ok_ || (std::isfinite(value) && (strict ? value > bound : value >= bound))) return *this;
  Fail(field, std::string("be finite and ") + (strict ? "> " : "≥ ") + Format(bound), Format(value));
  return *this;
}

OptionsCheck& OptionsCheck::IntAtLeast(std::string_view field, long long value, long long bound) {
  if (!ok_ || value >= bound) return *this;
  Fail(field, "be ≥ " + std::to_string(bound), std::to_string(value));
  return *this;
}

OptionsCheck& OptionsCheck::Nested(std::string_view field, Status inner_status, const std::string& inner_why) {
  if (!ok_ || inner_status == Status::kSolved) return *this;
  ok_ = false;
  if (why_ == nullptr) return *this;
  std::string text(type_);  // built apart: inner_why may view *why_
  text.append(".").append(field).append(": ").append(inner_why);
  *why_ = std::move(text);
  return *this;
}

}  // namespace concord::models
