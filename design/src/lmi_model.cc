#include "concord/design/lmi_model.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "concord/design/sdpa_format.h"
#include "concord/models/options_check.h"
#include "internal/validate_or_throw.h"

namespace concord::design {
namespace {

std::string Size(Eigen::Index r, Eigen::Index c) {
  std::ostringstream os;
  os << r << "×" << c;
  return os.str();
}

void ExpectSize(const char* what, Eigen::Index r, Eigen::Index c, Eigen::Index er, Eigen::Index ec) {
  if (r != er || c != ec) {
    throw std::invalid_argument(std::string(what) + " expects an operand of size " + Size(er, ec) + ", got " +
                                Size(r, c));
  }
}

// Dense product without operator* (AffineMatrix converts from MatrixXd, so
// M * N would be ambiguous inside this file).
Eigen::MatrixXd Mul(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd r(a.rows(), b.cols());
  r.noalias() = a.lazyProduct(b);
  return r;
}

}  // namespace

AffineMatrix::AffineMatrix(Eigen::Index rows, Eigen::Index cols) : constant_(Eigen::MatrixXd::Zero(rows, cols)) {}

AffineMatrix AffineMatrix::Term(int scalar_index, const Eigen::MatrixXd& coefficient) {
  AffineMatrix a(coefficient.rows(), coefficient.cols());
  a.terms_[scalar_index] = coefficient;
  return a;
}

AffineMatrix AffineMatrix::transpose() const {
  AffineMatrix t(constant_.transpose());
  for (const auto& [k, A] : terms_) t.terms_[k] = A.transpose();
  return t;
}

AffineMatrix AffineMatrix::block(Eigen::Index r0, Eigen::Index c0, Eigen::Index nr, Eigen::Index nc) const {
  if (r0 < 0 || c0 < 0 || nr < 0 || nc < 0 || r0 + nr > rows() || c0 + nc > cols()) {
    throw std::invalid_argument("AffineMatrix::block out of range of a " + Size(rows(), cols()) + " expression");
  }
  AffineMatrix b(constant_.block(r0, c0, nr, nc));
  for (const auto& [k, A] : terms_) b.terms_[k] = A.block(r0, c0, nr, nc);
  return b;
}

Eigen::MatrixXd AffineMatrix::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& y) const {
  Eigen::MatrixXd v = constant_;
  for (const auto& [k, A] : terms_) {
    if (k >= y.size())
      throw std::invalid_argument("AffineMatrix::Evaluate: y too short for scalar " + std::to_string(k));
    v += y(k) * A;
  }
  return v;
}

bool AffineMatrix::IsSymmetric(double tol) const {
  if (rows() != cols()) return false;
  if ((constant_ - constant_.transpose()).cwiseAbs().maxCoeff() > tol) return false;
  for (const auto& [k, A] : terms_) {
    if ((A - A.transpose()).cwiseAbs().maxCoeff() > tol) return false;
  }
  return true;
}

AffineMatrix& AffineMatrix::operator+=(const AffineMatrix& o) {
  ExpectSize("AffineMatrix +", o.rows(), o.cols(), rows(), cols());
  constant_ += o.constant_;
  for (const auto& [k, A] : o.terms_) {
    auto it = terms_.find(k);
    if (it == terms_.end()) {
      terms_[k] = A;
    } else {
      it->second += A;
    }
  }
  return *this;
}

AffineMatrix& AffineMatrix::operator-=(const AffineMatrix& o) {
  AffineMatrix neg = o;
  neg *= -1.0;
  return *this += neg;
}

AffineMatrix& AffineMatrix::operator*=(double s) {
  constant_ *= s;
  for (auto& [k, A] : terms_) A *= s;
  return *this;
}

AffineMatrix operator*(const Eigen::MatrixXd& M, const AffineMatrix& X) {
  if (M.cols() != X.rows()) {
    throw std::invalid_argument("constant × AffineMatrix expects an expression with " + std::to_string(M.cols()) +
                                " rows, got " + Size(X.rows(), X.cols()));
  }
  AffineMatrix r(Mul(M, X.constant_));
  for (const auto& [k, A] : X.terms_) r.terms_[k] = Mul(M, A);
  return r;
}

AffineMatrix operator*(const AffineMatrix& X, const Eigen::MatrixXd& M) {
  if (X.cols() != M.rows()) {
    throw std::invalid_argument("AffineMatrix × constant expects a constant with " + std::to_string(X.cols()) +
                                " rows, got " + Size(M.rows(), M.cols()));
  }
  AffineMatrix r(Mul(X.constant_, M));
  for (const auto& [k, A] : X.terms_) r.terms_[k] = Mul(A, M);
  return r;
}

AffineMatrix AffineMatrix::ScalarTimes(const AffineMatrix& s, const Eigen::MatrixXd& M) {
  ExpectSize("AffineMatrix::ScalarTimes", s.rows(), s.cols(), 1, 1);
  AffineMatrix r(s.constant_(0, 0) * M);
  for (const auto& [k, A] : s.terms_) r.terms_[k] = A(0, 0) * M;
  return r;
}

Eigen::MatrixXd KronConstant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  Eigen::MatrixXd K(A.rows() * B.rows(), A.cols() * B.cols());
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    for (Eigen::Index j = 0; j < A.cols(); ++j) K.block(i * B.rows(), j * B.cols(), B.rows(), B.cols()) = A(i, j) * B;
  }
  return K;
}

AffineMatrix Kron(const Eigen::MatrixXd& A, const AffineMatrix& X) {
  AffineMatrix r(KronConstant(A, X.constant()));
  for (const auto& [k, C] : X.terms()) r += AffineMatrix::Term(k, KronConstant(A, C));
  return r;
}

AffineMatrix Kron(const AffineMatrix& X, const Eigen::MatrixXd& A) {
  AffineMatrix r(KronConstant(X.constant(), A));
  for (const auto& [k, C] : X.terms()) r += AffineMatrix::Term(k, KronConstant(C, A));
  return r;
}

AffineMatrix Blocks(const std::vector<std::vector<AffineMatrix>>& blocks) {
  if (blocks.empty() || blocks[0].empty()) throw std::invalid_argument("Blocks expects at least one block");
  const size_t nc = blocks[0].size();
  std::vector<Eigen::Index> rs(blocks.size()), cs(nc);
  for (size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i].size() != nc) {
      throw std::invalid_argument("Blocks expects " + std::to_string(nc) + " blocks in block row " + std::to_string(i) +
                                  ", got " + std::to_string(blocks[i].size()));
    }
    rs[i] = blocks[i][0].rows();
  }
  for (size_t j = 0; j < nc; ++j) cs[j] = blocks[0][j].cols();
  Eigen::Index R = 0, C = 0;
  for (auto r : rs) R += r;
  for (auto c : cs) C += c;
  Eigen::MatrixXd constant = Eigen::MatrixXd::Zero(R, C);
  std::map<int, Eigen::MatrixXd> terms;
  Eigen::Index r0 = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    Eigen::Index c0 = 0;
    for (size_t j = 0; j < nc; ++j) {
      const AffineMatrix& b = blocks[i][j];
      if (b.rows() != rs[i] || b.cols() != cs[j]) {
        throw std::invalid_argument("Blocks expects block (" + std::to_string(i) + ", " + std::to_string(j) +
                                    ") of size " + Size(rs[i], cs[j]) + ", got " + Size(b.rows(), b.cols()));
      }
      constant.block(r0, c0, rs[i], cs[j]) = b.constant();
      for (const auto& [k, A] : b.terms()) {
        auto it = terms.find(k);
        if (it == terms.end()) it = terms.emplace(k, Eigen::MatrixXd::Zero(R, C)).first;
        it->second.block(r0, c0, rs[i], cs[j]) = A;
      }
      c0 += cs[j];
    }
    r0 += rs[i];
  }
  AffineMatrix out(constant);
  for (const auto& [k, A] : terms) out += AffineMatrix::Term(k, A);
  return out;
}

AffineMatrix SymmetricBlocks(const std::vector<std::vector<std::optional<AffineMatrix>>>& blocks) {
  const size_t n = blocks.size();
  for (size_t i = 0; i < n; ++i) {
    if (blocks[i].size() != n) {
      throw std::invalid_argument("SymmetricBlocks expects a square " + std::to_string(n) + "×" + std::to_string(n) +
                                  " grid of blocks, block row " + std::to_string(i) + " has " +
                                  std::to_string(blocks[i].size()));
    }
    if (!blocks[i][i]) throw std::invalid_argument("SymmetricBlocks: diagonal block " + std::to_string(i) + " is ⋆");
  }
  std::vector<Eigen::Index> sz(n);
  for (size_t i = 0; i < n; ++i) sz[i] = blocks[i][i]->rows();
  std::vector<std::vector<AffineMatrix>> full(n, std::vector<AffineMatrix>(n));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      if (blocks[i][j]) {
        full[i][j] = *blocks[i][j];
      } else if (blocks[j][i]) {
        full[i][j] = blocks[j][i]->transpose();
      } else {
        full[i][j] = AffineMatrix::Zero(sz[i], sz[j]);
      }
    }
  }
  AffineMatrix out = Blocks(full);
  if (!out.IsSymmetric(1e-12 * (1.0 + out.constant().cwiseAbs().maxCoeff()))) {
    throw std::invalid_argument("SymmetricBlocks: the completed matrix is not symmetric (check the given blocks)");
  }
  return out;
}

Status LmiOptions::Validate(std::string* why) const {
  return models::OptionsCheck("LmiOptions", why).NonNegative("strict_margin", strict_margin).status();
}

const Eigen::MatrixXd& LmiSolution::Value(const std::string& name) const {
  auto it = values.find(name);
  if (it == values.end()) throw std::out_of_range("LmiSolution has no value for variable '" + name + "'");
  return it->second;
}

LmiProblem::LmiProblem(LmiOptions options) : options_(options) { internal::ValidateOrThrow(options_); }

AffineMatrix LmiProblem::AddSymmetric(const std::string& name, Eigen::Index n) {
  if (n < 1) throw std::invalid_argument("LmiProblem::AddSymmetric('" + name + "') expects n ≥ 1");
  LmiVariableInfo v{name, n, n, true, num_scalars_, static_cast<int>(n * (n + 1) / 2)};
  AffineMatrix X(n, n);
  int k = num_scalars_;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i <= j; ++i) {
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, n);
      E(i, j) = 1.0;
      E(j, i) = 1.0;
      X += AffineMatrix::Term(k++, E);
    }
  }
  num_scalars_ = k;
  variables_.push_back(v);
  return X;
}

AffineMatrix LmiProblem::AddFull(const std::string& name, Eigen::Index rows, Eigen::Index cols) {
  if (rows < 1 || cols < 1) throw std::invalid_argument("LmiProblem::AddFull('" + name + "') expects rows, cols ≥ 1");
  LmiVariableInfo v{name, rows, cols, false, num_scalars_, static_cast<int>(rows * cols)};
  AffineMatrix X(rows, cols);
  int k = num_scalars_;
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(rows, cols);
      E(i, j) = 1.0;
      X += AffineMatrix::Term(k++, E);
    }
  }
  num_scalars_ = k;
  variables_.push_back(v);
  return X;
}

AffineMatrix LmiProblem::AddScalar(const std::string& name) { return AddFull(name, 1, 1); }

void LmiProblem::AddConstraint(const AffineMatrix& expr, LmiRelation relation, const std::string& name) {
  if (expr.rows() != expr.cols() || expr.rows() == 0) {
    throw std::invalid_argument("LmiProblem::AddConstraint('" + name + "') expects a square expression, got " +
                                Size(expr.rows(), expr.cols()));
  }
  const double tol = 1e-10 * (1.0 + expr.constant().cwiseAbs().maxCoeff());
  if (!expr.IsSymmetric(tol)) {
    throw std::invalid_argument("LmiProblem::AddConstraint('" + name + "') expects a symmetric expression");
  }
  for (const auto& [k, A] : expr.terms()) {
    if (k < 0 || k >= num_scalars_) {
      throw std::invalid_argument("LmiProblem::AddConstraint('" + name + "'): expression uses scalar " +
                                  std::to_string(k) + " not created by this problem");
    }
  }
  Constraint c;
  const bool negative = relation == LmiRelation::kNegativeDefinite || relation == LmiRelation::kNegativeSemidefinite;
  const bool strict = relation == LmiRelation::kNegativeDefinite || relation == LmiRelation::kPositiveDefinite;
  c.expr = negative ? -expr : expr;
  c.margin = strict ? options_.strict_margin : 0.0;
  c.name = name.empty() ? "lmi" + std::to_string(constraints_.size() + 1) : name;
  constraints_.push_back(std::move(c));
}

void LmiProblem::Minimize(const AffineMatrix& objective) {
  ExpectSize("LmiProblem::Minimize", objective.rows(), objective.cols(), 1, 1);
  objective_ = objective;
  objective_sign_ = 1.0;
}

void LmiProblem::Maximize(const AffineMatrix& objective) {
  ExpectSize("LmiProblem::Maximize", objective.rows(), objective.cols(), 1, 1);
  objective_ = -objective;
  objective_sign_ = -1.0;
}

SdpProblem LmiProblem::Lower() const {
  if (constraints_.empty()) throw std::invalid_argument("LmiProblem::Lower: no constraints");
  SdpProblem p;
  const int m = num_scalars_;
  p.c = Eigen::VectorXd::Zero(m);
  for (const auto& [k, A] : objective_.terms()) p.c(k) = A(0, 0);
  p.F.assign(m + 1, SdpMatrix{});
  std::vector<char> used(m, 0);
  for (size_t b = 0; b < constraints_.size(); ++b) {
    const Constraint& c = constraints_[b];
    const Eigen::Index n = c.expr.rows();
    p.block_sizes.push_back(static_cast<int>(n));
    // expr − margin I = C + Σ y_k A_k ⪰ 0  ⇔  F_k = A_k, F_0 = −(C − margin I).
    const Eigen::MatrixXd F0 = -(c.expr.constant() - c.margin * Eigen::MatrixXd::Identity(n, n));
    const int blk = static_cast<int>(b);
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i <= j; ++i) {
        const double v0 = 0.5 * (F0(i, j) + F0(j, i));
        if (v0 != 0.0) p.F[0].entries.push_back({blk, static_cast<int>(i), static_cast<int>(j), v0});
      }
    }
    for (const auto& [k, A] : c.expr.terms()) {
      for (Eigen::Index j = 0; j < n; ++j) {
        for (Eigen::Index i = 0; i <= j; ++i) {
          const double v = 0.5 * (A(i, j) + A(j, i));
          if (v != 0.0) {
            p.F[k + 1].entries.push_back({blk, static_cast<int>(i), static_cast<int>(j), v});
            used[k] = 1;
          }
        }
      }
    }
  }
  for (const LmiVariableInfo& v : variables_) {
    for (int k = v.first_scalar; k < v.first_scalar + v.num_scalars; ++k) {
      if (!used[k]) {
        throw std::invalid_argument("LmiProblem::Lower: variable '" + v.name + "' (scalar " +
                                    std::to_string(k - v.first_scalar) + ") appears in no constraint");
      }
    }
  }
  for (SdpMatrix& M : p.F) M.Canonicalize();
  return p;
}

std::map<std::string, Eigen::MatrixXd> LmiProblem::Unpack(const Eigen::Ref<const Eigen::VectorXd>& y) const {
  if (y.size() != num_scalars_) {
    throw std::invalid_argument("LmiProblem::Unpack expects y of length " + std::to_string(num_scalars_) + ", got " +
                                std::to_string(y.size()));
  }
  std::map<std::string, Eigen::MatrixXd> out;
  for (const LmiVariableInfo& v : variables_) {
    Eigen::MatrixXd M(v.rows, v.cols);
    int k = v.first_scalar;
    if (v.symmetric) {
      for (Eigen::Index j = 0; j < v.cols; ++j) {
        for (Eigen::Index i = 0; i <= j; ++i) M(i, j) = M(j, i) = y(k++);
      }
    } else {
      for (Eigen::Index j = 0; j < v.cols; ++j) {
        for (Eigen::Index i = 0; i < v.rows; ++i) M(i, j) = y(k++);
      }
    }
    out[v.name] = M;
  }
  return out;
}

LmiSolution LmiProblem::Solve(const SdpSolverOptions& options) const {
  LmiSolution s;
  s.sdp = SolveSdp(Lower(), options);
  if (s.sdp.y.size() == num_scalars_) {
    s.values = Unpack(s.sdp.y);
    s.objective = objective_sign_ * objective_.Evaluate(s.sdp.y)(0, 0);
    for (const Constraint& c : constraints_) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c.expr.Evaluate(s.sdp.y), Eigen::EigenvaluesOnly);
      s.constraint_margins.push_back(es.eigenvalues()(0));
    }
  }
  return s;
}

void LmiProblem::ExportSdpa(const std::string& path) const {
  WriteSdpaFile(Lower(), path,
                "exported by concord (LmiProblem); SDPA primal form: min c'y s.t. sum y_i F_i - F_0 >= 0");
}

LmiProblem LmiProblem::FromSdp(const SdpProblem& problem) {
  problem.Validate();
  LmiProblem lmi(LmiOptions{0.0});
  const int m = problem.num_variables();
  const AffineMatrix y = lmi.AddFull("y", m, 1);
  (void)y;
  for (int b = 0; b < problem.num_blocks(); ++b) {
    AffineMatrix e(-problem.DenseBlock(0, b));
    for (int i = 1; i <= m; ++i) {
      Eigen::MatrixXd Fi = problem.DenseBlock(i, b);
      if (Fi.cwiseAbs().maxCoeff() > 0.0) e += AffineMatrix::Term(i - 1, Fi);
    }
    lmi.AddConstraint(e, LmiRelation::kPositiveSemidefinite, "block" + std::to_string(b + 1));
  }
  AffineMatrix obj(1, 1);
  for (int i = 0; i < m; ++i) {
    if (problem.c(i) != 0.0) obj += AffineMatrix::Term(i, Eigen::MatrixXd::Constant(1, 1, problem.c(i)));
  }
  lmi.Minimize(obj);
  return lmi;
}

}  // namespace concord::design
