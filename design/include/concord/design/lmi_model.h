#pragma once
// LMI modelling: decision variables (symmetric n×n, full m×n, scalar),
// affine expressions of block matrices, LMI constraints and a linear
// objective, lowered to the SDPA standard form of sdp_problem.h:
//
//   minimise cᵀy  s.t.  F(y) = Σ y_i F_i − F_0 ⪰ 0,
//
// where y stacks the scalar unknowns of all variables (a symmetric n×n
// variable contributes its n(n+1)/2 upper-triangle entries, a full m×n
// variable its m·n entries in column-major order). Each constraint becomes
// one block of F. Solutions are mapped back to the named variables.
//
// Example (bounded-real lemma, minimise γ² for ẋ = Ax + Bw, z = Cx):
//   LmiProblem lmi;
//   AffineMatrix P = lmi.AddSymmetric("P", n);
//   AffineMatrix g = lmi.AddScalar("gamma2");
//   lmi.AddConstraint(SymmetricBlocks({{A.transpose() * P + P * A + C.transpose() * C, P * B},
//                                      {std::nullopt, -g * I}}), LmiRelation::kNegativeSemidefinite);
//   lmi.AddConstraint(P, LmiRelation::kPositiveDefinite);
//   lmi.Minimize(g);
//   LmiSolution s = lmi.Solve();   // s.Value("gamma2")

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "concord/design/sdp_problem.h"
#include "concord/design/sdp_solver.h"

namespace concord::design {

// An affine matrix expression  C + Σ_k y_k A_k  in the scalar unknowns y_k
// of an LmiProblem. Sizes are checked by every operation (throws
// std::invalid_argument "expects … of size r×c, got r'×c'").
class AffineMatrix {
 public:
  AffineMatrix() = default;
  AffineMatrix(Eigen::Index rows, Eigen::Index cols);  // zero
  // A constant (any Eigen matrix expression) converts implicitly.
  template <typename Derived>
  AffineMatrix(const Eigen::MatrixBase<Derived>& constant)  // NOLINT(google-explicit-constructor)
      : constant_(constant) {}
  static AffineMatrix Zero(Eigen::Index rows, Eigen::Index cols) { return AffineMatrix(rows, cols); }
  static AffineMatrix Identity(Eigen::Index n) { return AffineMatrix(Eigen::MatrixXd::Identity(n, n)); }
  // One scalar unknown times a coefficient matrix (used by LmiProblem).
  static AffineMatrix Term(int scalar_index, const Eigen::MatrixXd& coefficient);

  Eigen::Index rows() const { return constant_.rows(); }
  Eigen::Index cols() const { return constant_.cols(); }
  const Eigen::MatrixXd& constant() const { return constant_; }
  const std::map<int, Eigen::MatrixXd>& terms() const { return terms_; }

  AffineMatrix transpose() const;
  // Block (r0, c0) of size nr×nc.
  AffineMatrix block(Eigen::Index r0, Eigen::Index c0, Eigen::Index nr, Eigen::Index nc) const;
  // Value at the scalar unknowns y.
  Eigen::MatrixXd Evaluate(const Eigen::Ref<const Eigen::VectorXd>& y) const;
  // True when C and every A_k are symmetric to `tol` (max-norm).
  bool IsSymmetric(double tol = 1e-12) const;

  AffineMatrix& operator+=(const AffineMatrix& other);
  AffineMatrix& operator-=(const AffineMatrix& other);
  AffineMatrix& operator*=(double s);

  friend AffineMatrix operator+(AffineMatrix a, const AffineMatrix& b) { return a += b; }
  friend AffineMatrix operator-(AffineMatrix a, const AffineMatrix& b) { return a -= b; }
  friend AffineMatrix operator-(AffineMatrix a) { return a *= -1.0; }
  friend AffineMatrix operator*(AffineMatrix a, double s) { return a *= s; }
  friend AffineMatrix operator*(double s, AffineMatrix a) { return a *= s; }
  // Products with constant matrices: M·X and X·M.
  friend AffineMatrix operator*(const Eigen::MatrixXd& M, const AffineMatrix& X);
  friend AffineMatrix operator*(const AffineMatrix& X, const Eigen::MatrixXd& M);
  // Product of an affine 1×1 expression (e.g. a scalar variable) with a
  // constant matrix: (c + Σ y_k a_k) · M.
  static AffineMatrix ScalarTimes(const AffineMatrix& s, const Eigen::MatrixXd& M);

 private:
  Eigen::MatrixXd constant_;
  std::map<int, Eigen::MatrixXd> terms_;
};

// Kronecker products with constant matrices: A ⊗ X and X ⊗ A.
AffineMatrix Kron(const Eigen::MatrixXd& A, const AffineMatrix& X);
AffineMatrix Kron(const AffineMatrix& X, const Eigen::MatrixXd& A);
Eigen::MatrixXd KronConstant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

// Block matrix from rows of blocks; block sizes must agree along each block
// row and block column.
AffineMatrix Blocks(const std::vector<std::vector<AffineMatrix>>& blocks);
// Symmetric block matrix: a std::nullopt entry is a ⋆ block, filled with the
// transpose of its mirror (i, j) ← (j, i)ᵀ; when both mirrors are ⋆ the block
// is zero (its size taken from its block row and column). Diagonal blocks
// must be given and symmetric.
AffineMatrix SymmetricBlocks(const std::vector<std::vector<std::optional<AffineMatrix>>>& blocks);

// Relation of an LMI  expr ⋈ 0.
enum class LmiRelation {
  kNegativeDefinite,      // expr ≺ 0   lowered as −expr − margin·I ⪰ 0
  kNegativeSemidefinite,  // expr ⪯ 0   lowered as −expr ⪰ 0
  kPositiveDefinite,      // expr ≻ 0   lowered as expr − margin·I ⪰ 0
  kPositiveSemidefinite,  // expr ⪰ 0
};

struct LmiOptions {
  // Strictness margin of ≺ and ≻ (absolute, in the units of the
  // expression): expr ≻ 0 is imposed as λ_min(expr) ≥ strict_margin.
  double strict_margin = 1e-8;
  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule (strict_margin finite and ≥ 0). LmiProblem's constructor throws
  // std::invalid_argument with that message.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct LmiVariableInfo {
  std::string name;
  Eigen::Index rows = 0, cols = 0;
  bool symmetric = false;
  int first_scalar = 0;  // index of its first scalar unknown in y
  int num_scalars = 0;
};

struct LmiSolution {
  SdpResult sdp;                                  // the solver's result (status, y, dual, DIMACS errors, ...)
  std::map<std::string, Eigen::MatrixXd> values;  // every variable at y (empty unless sdp.y is set)
  double objective = std::numeric_limits<double>::quiet_NaN();  // including the constant offset
  // Smallest eigenvalue of each constraint's expression (oriented so that ≥ 0 means satisfied:
  // λ_min(expr) for ⪰/≻, λ_min(−expr) for ⪯/≺), recomputed from the named variables.
  std::vector<double> constraint_margins;
  const Eigen::MatrixXd& Value(const std::string& name) const;  // throws std::out_of_range
};

class LmiProblem {
 public:
  explicit LmiProblem(LmiOptions options = {});

  AffineMatrix AddSymmetric(const std::string& name, Eigen::Index n);
  AffineMatrix AddFull(const std::string& name, Eigen::Index rows, Eigen::Index cols);
  AffineMatrix AddScalar(const std::string& name);  // 1×1

  // Adds expr ⋈ 0. expr must be square and symmetric (throws otherwise).
  void AddConstraint(const AffineMatrix& expr, LmiRelation relation, const std::string& name = "");
  // Linear objective: minimise (or maximise) a 1×1 affine expression.
  void Minimize(const AffineMatrix& objective);
  void Maximize(const AffineMatrix& objective);

  int num_scalars() const { return num_scalars_; }
  const std::vector<LmiVariableInfo>& variables() const { return variables_; }
  // Lowers to the SDPA standard form (one block per constraint). Throws
  // std::invalid_argument when a scalar unknown appears in no constraint
  // (its column of F would be zero).
  SdpProblem Lower() const;
  // Maps y (length num_scalars()) back to the named variables.
  std::map<std::string, Eigen::MatrixXd> Unpack(const Eigen::Ref<const Eigen::VectorXd>& y) const;
  LmiSolution Solve(const SdpSolverOptions& options = {}) const;
  void ExportSdpa(const std::string& path) const;

  // An SDPA problem as an LMI problem: one full m×1 variable "y" and one
  // constraint per block (Σ y_i F_i − F_0 ⪰ 0), objective cᵀy.
  static LmiProblem FromSdp(const SdpProblem& problem);

 private:
  struct Constraint {
    AffineMatrix expr;  // oriented: expr ⪰ margin·I
    double margin = 0.0;
    std::string name;
  };
  LmiOptions options_;
  int num_scalars_ = 0;
  std::vector<LmiVariableInfo> variables_;
  std::vector<Constraint> constraints_;
  AffineMatrix objective_ = AffineMatrix(1, 1);
  double objective_sign_ = 1.0;  // −1 when maximising
};

}  // namespace concord::design
