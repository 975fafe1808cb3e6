#pragma once
// Nussbaum-type gains for unknown control directions (thesis Definition 5.1,
// used in (5.13), (5.24), (5.28)). A continuous N(ζ) is of Nussbaum type when
//
//   limsup_{s→+∞} (1/s) ∫_0^s N(ζ) dζ = +∞,   liminf_{s→+∞} (1/s) ∫_0^s N(ζ) dζ = −∞.
//
// Three kinds (the thesis lists all three after Definition 5.1; Section 5.4
// uses ζ² sin ζ):
//   kZeta2Sin     N(ζ) = ζ² sin ζ,             ∫_0^s N = −s² cos s + 2 s sin s + 2 cos s − 2
//   kZeta2Cos     N(ζ) = ζ² cos ζ,             ∫_0^s N =  s² sin s + 2 s cos s − 2 sin s
//   kExpZeta2Cos  N(ζ) = e^{ζ²} cos(πζ/2),     ∫_0^s N by composite Gauss–Legendre quadrature
//
// Naming: ζ here is the Nussbaum argument only (the thesis also calls the
// sliding-mode filter state ζ in (5.19); that one is ξ in
// sliding_mode_filter.h).
//
// The exponential kind grows like e^{ζ²}: at the thesis' start ζ(0) = 3.1π
// its envelope is e^{94.8} ≈ 1.4e41, and ζ only grows ((5.13): ζ̇ ≥ 0), so
// Setup() rejects a start whose envelope e^{ζ(0)²} exceeds
// `max_initial_envelope` (docs/thesis_notes.md, Chapter 5). Value()/Derivative() never
// throw or allocate; they return ±Inf/NaN when e^{ζ²} overflows (|ζ| > 26.6)
// and callers check finiteness.
#include <string>
#include <string_view>

#include "concord/models/status.h"

namespace concord::online {

enum class NussbaumType { kZeta2Sin, kZeta2Cos, kExpZeta2Cos };

// "zeta2_sin", "zeta2_cos", "exp_zeta2_cos".
std::string_view NussbaumTypeName(NussbaumType type);
// Parses one of the names above; false (and *type untouched) otherwise.
bool ParseNussbaumType(std::string_view name, NussbaumType* type);

struct NussbaumGainOptions {
  NussbaumType type = NussbaumType::kZeta2Sin;
  // ζ(0), the initial Nussbaum argument (finite). Thesis Section 5.4: 3.1π.
  double zeta0 = 3.1 * 3.14159265358979323846;
  // Setup check for the growth of N near the start: the envelope |N| ≤ E(ζ)
  // (E = ζ² for the polynomial kinds, e^{ζ²} for kExpZeta2Cos) at ζ(0) must
  // be ≤ this (> 0). The default 1e6 admits every polynomial start up to
  // |ζ(0)| = 1000 and exponential starts up to |ζ(0)| = √ln 1e6 ≈ 3.72; it
  // rejects e^{ζ²} cos(πζ/2) with ζ(0) = 3.1π (envelope 1.4e41).
  double max_initial_envelope = 1e6;
  // kInvalidInput with `message` (struct, field, value, rule) or kSolved.
  [[nodiscard]] Status Validate(std::string* message = nullptr) const;
};

class NussbaumGain {
 public:
  NussbaumGain() = default;
  // Checks the options (kInvalidInput with `message`).
  [[nodiscard]] Status Setup(const NussbaumGainOptions& options, std::string* message = nullptr);
  bool is_set_up() const { return set_up_; }
  const NussbaumGainOptions& options() const { return options_; }
  NussbaumType type() const { return options_.type; }

  // N(ζ). Works before Setup() too (type kZeta2Sin by default).
  double Value(double zeta) const;
  // dN/dζ.
  double Derivative(double zeta) const;
  // The envelope E(ζ) ≥ |N(ζ)| (ζ² or e^{ζ²}).
  double Envelope(double zeta) const;
  // ∫_0^s N(ζ) dζ: closed form for the polynomial kinds; for kExpZeta2Cos
  // composite 8-point Gauss–Legendre on panels of width ≤ 0.05 (relative
  // error below 1e-12 for |s| ≤ 20; more than 26.6 overflows).
  double Integral(double s) const;

 private:
  NussbaumGainOptions options_;
  bool set_up_ = false;
};

}  // namespace concord::online
