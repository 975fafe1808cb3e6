#pragma once
// OptionsCheck: how every `<Thing>Options::Validate(std::string* why)` states
// the first rule it finds broken (docs/style.md item 6). The message names the
// struct, the field, the rule and the value:
//
//   "ZbfQpOptions.gamma must be > 0, got -1"
//
// Use: chain the checks, return status() —
//
//   return models::OptionsCheck("ZbfQpOptions", why).Positive("gamma", gamma).Positive("min_gap_m", min_gap_m)
//       .status();
//
// After the first failure the remaining checks are skipped, so *why holds the
// first broken rule only. Validate() runs once, at setup: this allocates.

#include <span>
#include <string>
#include <string_view>

#include "concord/models/status.h"

namespace concord::models {

class OptionsCheck {
 public:
  // `type` is the struct's name; `why` (may be null) receives the message on
  // the first failure and is left alone otherwise.
  OptionsCheck(std::string_view type, std::string* why);

  // Finite (not NaN, not ±∞).
  OptionsCheck& Finite(std::string_view field, double value);
  // Finite and > 0.
  OptionsCheck& Positive(std::string_view field, double value);
  // Finite and ≥ 0.
  OptionsCheck& NonNegative(std::string_view field, double value);
  // Every entry finite and > 0; the message names the entry ("alpha[3]").
  OptionsCheck& PositiveEach(std::string_view field, std::span<const double> values);
  // Not NaN and > 0 (+∞ allowed: "no limit").
  OptionsCheck& PositiveOrInfinity(std::string_view field, double value);
  // Finite and in the interval from lo to hi, each end open or closed.
  OptionsCheck& InRange(std::string_view field, double value, double lo, bool lo_closed, double hi, bool hi_closed);
  // Finite and ≥ bound, or > bound with `strict`.
  OptionsCheck& AtLeast(std::string_view field, double value, double bound, bool strict = false);
  // Integers: ≥ bound.
  OptionsCheck& IntAtLeast(std::string_view field, long long value, long long bound);
  // A rule of its own: fails when !ok with "<type>.<field> must <rule>, got <got>".
  OptionsCheck& Rule(bool ok, std::string_view field, std::string_view rule, std::string_view got);
  OptionsCheck& Rule(bool ok, std::string_view field, std::string_view rule, double got);
  // A nested options struct (or any part with its own Validate): fails with
  // "<type>.<field>: <inner message>" when `inner_status` is not kSolved.
  // `inner_why` is a reference read when this runs, so a chain may fill it in an earlier
  // argument: .Nested("sdp", sdp.Validate(&inner), inner).
  OptionsCheck& Nested(std::string_view field, Status inner_status, const std::string& inner_why);

  bool ok() const { return ok_; }
  Status status() const { return ok_ ? Status::kSolved : Status::kInvalidInput; }

  // The shortest text that reads back to the same double ("-1", "0.1", "1e-08", "inf", "nan").
  static std::string Format(double value);

 private:
  void Fail(std::string_view field, std::string_view rule, std::string_view got);

  std::string_view type_;
  std::string* why_;
  bool ok_ = true;
};

}  // namespace concord::models
