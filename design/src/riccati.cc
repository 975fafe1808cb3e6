#include "concord/design/riccati.h"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "concord/models/options_check.h"
#include "internal/lyapunov_solver.h"
#include "internal/schur_reorder.h"

namespace concord::design {
namespace {

using Mat = Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;
using internal::ComputeRealSchur;
using internal::ReorderSchur;

std::string SizeText(Eigen::Index rows, Eigen::Index cols) { return std::to_string(rows) + "×" + std::to_string(cols); }

void ExpectSize(const char* who, const char* name, const Eigen::Ref<const Mat>& M, Eigen::Index rows,
                Eigen::Index cols) {
  if (M.rows() != rows || M.cols() != cols)
    throw std::invalid_argument(std::string(who) + " expects " + name + " of size " + SizeText(rows, cols) + ", got " +
                                SizeText(M.rows(), M.cols()));
  if (!M.allFinite()) throw std::invalid_argument(std::string(who) + ": " + name + " has a non-finite entry");
}

void ExpectSymmetric(const char* who, const char* name, const Mat& M, double tol) {
  const double asym = (M - M.transpose()).norm();
  if (asym > tol * std::max(1.0, M.norm())) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " expects %s symmetric, got ‖%s − %sᵀ‖_F = %.3g", name, name, name, asym);
    throw std::invalid_argument(std::string(who) + buf);
  }
}

// The equation with S and E made explicit.
struct Equation {
  int n = 0, m = 0;
  bool has_s = false, has_e = false;
  Mat A, B, Q, R, S, E, Einv;
};

Equation CheckEquation(const char* who, const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B,
                       const Eigen::Ref<const Mat>& Q, const Eigen::Ref<const Mat>& R, const Eigen::Ref<const Mat>& S,
                       const Eigen::Ref<const Mat>& E, const RiccatiOptions& options, bool discrete) {
  std::string msg;
  if (options.Validate(&msg) != Status::kSolved) throw std::invalid_argument(std::string(who) + ": " + msg);
  const Eigen::Index n = A.rows();
  if (n < 1 || A.cols() != n)
    throw std::invalid_argument(std::string(who) + " expects A square and non-empty, got " +
                                SizeText(A.rows(), A.cols()));
  if (B.rows() != n || B.cols() < 1)
    throw std::invalid_argument(std::string(who) + " expects B of size " + std::to_string(n) + "×m with m ≥ 1, got " +
                                SizeText(B.rows(), B.cols()));
  const Eigen::Index m = B.cols();
  ExpectSize(who, "A", A, n, n);
  ExpectSize(who, "B", B, n, m);
  ExpectSize(who, "Q", Q, n, n);
  ExpectSize(who, "R", R, m, m);
  Equation eq;
  eq.n = static_cast<int>(n);
  eq.m = static_cast<int>(m);
  eq.A = A;
  eq.B = B;
  eq.Q = Q;
  eq.R = R;
  eq.has_s = S.size() > 0;
  eq.has_e = E.size() > 0;
  if (eq.has_s) ExpectSize(who, "S", S, n, m);
  if (eq.has_e) ExpectSize(who, "E", E, n, n);
  eq.S = eq.has_s ? Mat(S) : Mat::Zero(n, m);
  eq.E = eq.has_e ? Mat(E) : Mat::Identity(n, n);
  ExpectSymmetric(who, "Q", eq.Q, options.symmetry_tolerance);
  ExpectSymmetric(who, "R", eq.R, options.symmetry_tolerance);
  eq.Q = 0.5 * (eq.Q + eq.Q.transpose()).eval();
  eq.R = 0.5 * (eq.R + eq.R.transpose()).eval();
  const double rmin = Eigen::SelfAdjointEigenSolver<Mat>(eq.R, Eigen::EigenvaluesOnly).eigenvalues()(0);
  char buf[200];
  if (!discrete && !(rmin > 0.0)) {
    std::snprintf(buf, sizeof buf, " expects R positive definite (CARE), got λ_min(R) = %.6g", rmin);
    throw std::invalid_argument(std::string(who) + buf);
  }
  if (discrete && rmin < -options.symmetry_tolerance * std::max(1.0, eq.R.norm())) {
    std::snprintf(buf, sizeof buf, " expects R positive semidefinite (DARE), got λ_min(R) = %.6g", rmin);
    throw std::invalid_argument(std::string(who) + buf);
  }
  if (eq.has_e) {
    Eigen::PartialPivLU<Mat> lu(eq.E);
    const double rc = lu.rcond();
    if (!(rc > options.singular_e_tolerance)) {
      std::snprintf(buf, sizeof buf, " expects E nonsingular, got rcond(E) = %.3g", rc);
      throw std::invalid_argument(std::string(who) + buf);
    }
    eq.Einv = lu.inverse();
  } else {
    eq.Einv = Mat::Identity(n, n);
  }
  return eq;
}

// Residual, gain and closed-loop matrix at X.
struct Evaluation {
  bool ok = false;  // the gain could be formed (DARE: R + BᵀXB ≻ 0)
  Mat K, Res, F;    // F = E⁻¹(A − BK)
  double res_norm = std::numeric_limits<double>::infinity();
  double term_norm = 0.0;
};

Evaluation EvaluateCare(const Equation& eq, const Eigen::LLT<Mat>& r_llt, const Mat& X) {
  Evaluation ev;
  const Mat XE = eq.has_e ? Mat(X * eq.E) : X;
  const Mat M1 = XE.transpose() * eq.B + eq.S;  // EᵀXB + S
  ev.K = r_llt.solve(M1.transpose());
  const Mat AtXE = eq.A.transpose() * XE;
  const Mat MK = M1 * ev.K;
  ev.Res = AtXE + AtXE.transpose() - MK + eq.Q;
  ev.Res = 0.5 * (ev.Res + ev.Res.transpose()).eval();
  ev.res_norm = ev.Res.norm();
  ev.term_norm = 2.0 * AtXE.norm() + MK.norm() + eq.Q.norm();
  ev.F = eq.A - eq.B * ev.K;
  if (eq.has_e) ev.F = eq.Einv * ev.F;
  ev.ok = ev.K.allFinite() && ev.Res.allFinite();
  return ev;
}

Evaluation EvaluateDare(const Equation& eq, const Mat& X) {
  Evaluation ev;
  const Mat XB = X * eq.B;
  Mat Rt = eq.R + eq.B.transpose() * XB;
  Rt = 0.5 * (Rt + Rt.transpose()).eval();
  // R + BᵀXB must be nonsingular, not definite: it is indefinite at the
  // stabilising solutions of DAREX 1.2 and 1.4.
  Eigen::PartialPivLU<Mat> lu(Rt);
  const Mat M1 = eq.A.transpose() * XB + eq.S;  // AᵀXB + S
  ev.K = lu.solve(M1.transpose());
  ev.ok = lu.rcond() > std::numeric_limits<double>::epsilon();
  const Mat AtXA = eq.A.transpose() * X * eq.A;
  const Mat EtXE = eq.has_e ? Mat(eq.E.transpose() * X * eq.E) : X;
  const Mat MK = M1 * ev.K;
  ev.Res = AtXA - EtXE - MK + eq.Q;
  ev.Res = 0.5 * (ev.Res + ev.Res.transpose()).eval();
  ev.res_norm = ev.Res.norm();
  ev.term_norm = AtXA.norm() + EtXE.norm() + MK.norm() + eq.Q.norm();
  ev.F = eq.A - eq.B * ev.K;
  if (eq.has_e) ev.F = eq.Einv * ev.F;
  ev.ok = ev.ok && ev.K.allFinite() && ev.Res.allFinite();
  return ev;
}

// The residual of the evaluation recomputed in extended precision (long
// double, 64-bit significand): the double evaluation loses up to
// cond(R)·u relative in R⁻¹ (CAREX 2.2, cond(R) = 4e8: the double residual
// reads 5e-13 where the true one is 1e-9). Replaces ev->Res and ev->res_norm;
// K and F keep their double values (they only steer the Newton step).
using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

void RecomputeResidualExtended(const Equation& eq, const Mat& Xd, bool discrete, Evaluation* ev) {
  const LMat A = eq.A.cast<long double>(), B = eq.B.cast<long double>(), Q = eq.Q.cast<long double>(),
             R = eq.R.cast<long double>(), S = eq.S.cast<long double>(), X = Xd.cast<long double>();
  LMat Res;
  if (!discrete) {
    const LMat XE = eq.has_e ? LMat(X * eq.E.cast<long double>()) : X;
    const LMat M1 = XE.transpose() * B + S;
    const LMat AtXE = A.transpose() * XE;
    Eigen::LLT<LMat> llt(R);
    if (llt.info() != Eigen::Success) return;
    Res = AtXE + AtXE.transpose() - M1 * llt.solve(M1.transpose()) + Q;
  } else {
    const LMat XB = X * B;
    const LMat M1 = A.transpose() * XB + S;
    LMat Rt = R + B.transpose() * XB;
    Rt = (0.5L * (Rt + Rt.transpose())).eval();
    Eigen::PartialPivLU<LMat> lu(Rt);
    const LMat EtXE = eq.has_e ? LMat(eq.E.cast<long double>().transpose() * X * eq.E.cast<long double>()) : X;
    Res = A.transpose() * X * A - EtXE - M1 * lu.solve(M1.transpose()) + Q;
  }
  Res = (0.5L * (Res + Res.transpose())).eval();
  const Mat Rd = Res.cast<double>();
  if (!Rd.allFinite()) return;
  ev->Res = Rd;
  ev->res_norm = static_cast<double>(Res.norm());
}

// Newton correction at an evaluation: CARE FᵀN' + N'F = −Res, DARE
// FᵀN'F − N' = −Res, N = E⁻ᵀN'E⁻¹, solved in the balanced coordinates
// F_d = D⁻¹FD, N_d = DN'D when the Schur form of F itself fails (d from
// the balancing of the Schur stage). Also returns the
// eigenvalues of F from its Schur form.
bool NewtonCorrection(const Equation& eq, const Eigen::VectorXd& d_stage, const Evaluation& ev, bool discrete, Mat* N,
                      Eigen::VectorXcd* eig) {
  Eigen::VectorXd d = Eigen::VectorXd::Ones(eq.n);
  Mat Fd = ev.F, T, U;
  if (!ComputeRealSchur(Fd, &T, &U)) {  // retry in the balanced coordinates
    d = d_stage;
    Fd = d.cwiseInverse().asDiagonal() * ev.F * d.asDiagonal();
    if (!ComputeRealSchur(Fd, &T, &U)) return false;
  }
  const Eigen::VectorXd dinv = d.cwiseInverse();
  const int n = eq.n;
  eig->resize(n);
  for (int i = 0; i < n;) {
    double re, im;
    internal::SchurBlockEigenvalue(T, i, &re, &im);
    if (internal::SchurBlockSize(T, i) == 2) {
      (*eig)(i) = {re, im};
      (*eig)(i + 1) = {re, -im};
      i += 2;
    } else {
      (*eig)(i) = {re, 0.0};
      i += 1;
    }
  }
  const Mat Cd = -(d.asDiagonal() * ev.Res * d.asDiagonal());
  const Mat C = U.transpose() * Cd * U;
  Mat Z;
  const bool solved =
      discrete ? internal::SolveQuasiTriangularStein(T, C, &Z) : internal::SolveQuasiTriangularLyapunov(T, C, &Z);
  if (!solved) return false;
  Mat Np = U * Z * U.transpose();
  Np = dinv.asDiagonal() * (0.5 * (Np + Np.transpose())) * dinv.asDiagonal();
  *N = eq.has_e ? Mat(eq.Einv.transpose() * Np * eq.Einv) : Np;
  return N->allFinite();
}

// The equation in the coordinates of the Schur stage: E and (CARE) S
// eliminated, then balanced by x = Dz, D = diag(d).
struct Prepared {
  Mat A, G, Q;  // CARE: Â, Ĝ = B̂R⁻¹B̂ᵀ, Q̂ (balanced)
  Mat B, S, R;  // DARE: B̂, S, R (balanced); A, Q as above
  Eigen::VectorXd d;
};

// Symplectic diagonal balancing (Parlett–Reinsch with powers of 2, tied so
// that the Hamiltonian stays Hamiltonian): index i of the Hamiltonian is
// scaled by d_i and index n+i by 1/d_i, i.e. A ← D⁻¹AD, G ← D⁻¹GD⁻¹,
// Q ← DQD. The 1-norms of row i (A, G) and column i (A, Q) are equalised.
Eigen::VectorXd BalanceHamiltonian(Mat& A, Mat& G, Mat& Q) {
  const int n = static_cast<int>(A.rows());
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const double c = A.col(i).lpNorm<1>() - std::abs(A(i, i)) + Q.col(i).lpNorm<1>();
      const double r = A.row(i).lpNorm<1>() - std::abs(A(i, i)) + G.row(i).lpNorm<1>();
      if (!(c > 0.0) || !(r > 0.0) || !std::isfinite(c) || !std::isfinite(r)) continue;
      const double f = std::exp2(std::round(0.5 * std::log2(r / c)));
      if (f == 1.0 || !(c * f + r / f < 0.95 * (c + r))) continue;
      const double aii = A(i, i);
      A.col(i) *= f;
      A.row(i) /= f;
      A(i, i) = aii;
      Q.col(i) *= f;
      Q.row(i) *= f;
      G.col(i) /= f;
      G.row(i) /= f;
      d(i) *= f;
      changed = true;
    }
    if (!changed) break;
  }
  return d;
}

Prepared Prepare(const Equation& eq, const Eigen::LLT<Mat>& r_llt, bool discrete, bool balance) {
  Prepared pr;
  const int n = eq.n;
  pr.A = eq.A;
  pr.Q = eq.Q;
  Mat Bhat = eq.B;
  if (!discrete && eq.has_s) {
    pr.A -= eq.B * r_llt.solve(eq.S.transpose());
    const Mat Ls = r_llt.matrixL().solve(eq.S.transpose());  // L⁻¹Sᵀ
    pr.Q -= Ls.transpose() * Ls;
  }
  if (eq.has_e) {
    pr.A = eq.Einv * pr.A;
    Bhat = eq.Einv * eq.B;
  }
  if (!discrete) {
    const Mat W = r_llt.matrixL().solve(Bhat.transpose());  // L⁻¹B̂ᵀ
    pr.G = W.transpose() * W;
  } else {
    const double rn = eq.R.norm();
    pr.G = Bhat * Bhat.transpose() / (rn > 0.0 ? rn : 1.0);  // only steers the balancing
  }
  pr.d = Eigen::VectorXd::Ones(n);
  if (balance) pr.d = BalanceHamiltonian(pr.A, pr.G, pr.Q);
  if (discrete) {
    pr.B = pr.d.cwiseInverse().asDiagonal() * Bhat;
    pr.S = pr.d.asDiagonal() * eq.S;
    pr.R = eq.R;
  }
  return pr;
}

// The Schur stage at one scaling ρ: X from the stable invariant subspace.
struct SubspaceStage {
  bool ok = false;
  Status status = Status::kNumericalFailure;
  std::string message;
  Mat X;
  double rho = 1.0, scaled_norm = 0.0;  // ‖ρU₂U₁⁻¹‖_F in balanced coordinates
  int num_stable = -1, num_swaps = 0;
  double max_swap_error = 0.0, u1_rcond = 0.0;
};

SubspaceStage SchurStage(const Equation& eq, const Prepared& pr, bool discrete, double rho) {
  SubspaceStage st;
  st.rho = rho;
  const int n = eq.n, m = eq.m;
  Mat T, U;
  if (!discrete) {
    // (6.4) with E, S: Hamiltonian [Â −ρĜ; −Q̂/ρ −Âᵀ].
    Mat H(2 * n, 2 * n);
    H << pr.A, -rho * pr.G, -pr.Q / rho, -pr.A.transpose();
    if (!ComputeRealSchur(H, &T, &U)) {
      st.message = "the Schur decomposition of the Hamiltonian did not converge";
      return st;
    }
  } else {
    // Extended pencil L − λM (Q, S, R scaled by 1/ρ), no R⁻¹ needed.
    const int N = 2 * n + m;
    Mat Lx = Mat::Zero(N, N), Mx = Mat::Zero(N, N);
    Lx.block(0, 0, n, n) = pr.A;
    Lx.block(0, 2 * n, n, m) = pr.B;
    Lx.block(n, 0, n, n) = -pr.Q / rho;
    Lx.block(n, n, n, n).setIdentity();
    Lx.block(n, 2 * n, n, m) = -pr.S / rho;
    Lx.block(2 * n, 0, m, n) = pr.S.transpose() / rho;
    Lx.block(2 * n, 2 * n, m, m) = pr.R / rho;
    Mx.block(0, 0, n, n).setIdentity();
    Mx.block(n, n, n, n) = pr.A.transpose();
    Mx.block(2 * n, n, m, n) = -pr.B.transpose();
    // Compression: the last 2n columns of the Q factor of the last block
    // column [B̂; −S/ρ; R/ρ] are orthogonal to it and remove the inputs.
    Eigen::HouseholderQR<Mat> qr(Lx.rightCols(m));
    const Mat Qw = qr.householderQ() * Mat::Identity(N, N);
    const Mat Q2 = Qw.rightCols(2 * n);
    const Mat L = Q2.transpose() * Lx.leftCols(2 * n);
    const Mat M = Q2.transpose() * Mx.leftCols(2 * n);
    // Cayley transform: (L + M)⁻¹(L − M) has μ = (λ − 1)/(λ + 1); the other sign
    // gives 1/μ. Both map |λ| < 1 to Re μ < 0.
    Eigen::PartialPivLU<Mat> lu_plus(L + M), lu_minus(L - M);
    const double rc_plus = lu_plus.rcond(), rc_minus = lu_minus.rcond();
    const Mat Tc = rc_plus >= rc_minus ? Mat(lu_plus.solve(L - M)) : Mat(lu_minus.solve(L + M));
    if (!(std::max(rc_plus, rc_minus) > 0.0) || !Tc.allFinite() || !ComputeRealSchur(Tc, &T, &U)) {
      st.message = "the Cayley transform of the symplectic pencil could not be formed or reduced";
      return st;
    }
  }
  const internal::SchurReorderResult reorder = ReorderSchur(T, U, [](double re, double) { return re < 0.0; });
  st.num_swaps = reorder.num_swaps;
  st.max_swap_error = reorder.max_swap_error;
  st.num_stable = reorder.num_selected;
  if (!reorder.ok) {
    st.message = "Schur reordering failed: two adjacent blocks share an eigenvalue";
    return st;
  }
  if (reorder.num_selected != n) {
    st.status = Status::kNoStabilizingSolution;
    st.message = std::to_string(reorder.num_selected) + " eigenvalues in the stable region, " + std::to_string(n) +
                 " needed: eigenvalues on the " + (discrete ? "unit circle" : "imaginary axis");
    return st;
  }
  // X = E⁻ᵀ D⁻¹(ρ U₂U₁⁻¹)D⁻¹ E⁻¹.
  Eigen::PartialPivLU<Mat> lu(U.topLeftCorner(n, n).transpose());
  st.u1_rcond = lu.rcond();
  if (st.u1_rcond > 0.0) {
    Mat Y = lu.solve(U.bottomLeftCorner(n, n).transpose());  // Yᵀ = U₁⁻ᵀU₂ᵀ
    Y = (0.5 * rho) * (Y + Y.transpose()).eval();
    st.scaled_norm = Y.norm();
    const Eigen::VectorXd dinv = pr.d.cwiseInverse();
    Y = dinv.asDiagonal() * Y * dinv.asDiagonal();
    st.X = eq.has_e ? Mat(eq.Einv.transpose() * Y * eq.Einv) : Y;
  }
  if (!(st.u1_rcond > 0.0) || !st.X.allFinite()) {
    st.status = Status::kNoStabilizingSolution;
    st.message = "U₁ is singular: the stable subspace is not the graph of a solution";
    st.X.resize(0, 0);
    return st;
  }
  st.ok = true;
  st.status = Status::kSolved;
  return st;
}

bool MeetsTolerance(const RiccatiResult& r, double rel_residual_tolerance, const RiccatiOptions& options) {
  return r.rel_residual <= rel_residual_tolerance || r.backward_error <= options.backward_error_tolerance;
}

// Newton refinement of the stage's X on the original equation, then the
// verdict. Each pass computes the correction at the current X, which is also
// the accuracy estimate.
RiccatiResult RefineAndAssess(const Equation& eq, const Eigen::LLT<Mat>& r_llt, const Eigen::VectorXd& d,
                              const RiccatiOptions& options, bool discrete, SubspaceStage stage) {
  RiccatiResult result;
  result.scaling = stage.rho;
  result.num_stable_eigenvalues = stage.num_stable;
  result.num_swaps = stage.num_swaps;
  result.max_swap_error = stage.max_swap_error;
  result.u1_rcond = stage.u1_rcond;
  if (!stage.ok) {
    result.status = stage.status;
    result.message = stage.message;
    return result;
  }
  Mat X = std::move(stage.X);
  auto evaluate = [&](const Mat& Y, bool extended) {
    Evaluation e = discrete ? EvaluateDare(eq, Y) : EvaluateCare(eq, r_llt, Y);
    if (extended && e.ok) RecomputeResidualExtended(eq, Y, discrete, &e);
    return e;
  };
  Evaluation ev = evaluate(X, false);
  const double xnorm0 = X.norm();
  result.schur_rel_residual = xnorm0 > 0.0 ? ev.res_norm / xnorm0 : ev.res_norm;
  Eigen::VectorXcd eig;
  bool have_eig = false;
  // Phase 0 refines with residuals in double; phase 1 (n ≤
  // options.extended_precision_max_n) continues from its X with residuals in
  // long double, which is what lets Newton reach the true residual when the
  // double evaluation cannot see it (CAREX 2.2).
  const int phases = eq.n <= options.extended_precision_max_n ? 2 : 1;
  for (int phase = 0; phase < phases; ++phase) {
    if (phase == 1) {
      if (!ev.ok) break;
      RecomputeResidualExtended(eq, X, discrete, &ev);
      result.extended_precision_residual = true;
    }
    for (int it = 0;; ++it) {
      Mat N;
      have_eig = ev.ok && NewtonCorrection(eq, d, ev, discrete, &N, &eig);
      if (!have_eig) break;
      const double xnorm = X.norm();
      result.accuracy_estimate = xnorm > 0.0 ? N.norm() / xnorm : N.norm();
      if (it >= options.max_newton_iterations || N.norm() <= options.newton_step_tolerance * xnorm) break;
      Mat Xn = X + N;
      Xn = 0.5 * (Xn + Xn.transpose()).eval();
      Evaluation evn = evaluate(Xn, phase == 1);
      if (!evn.ok || !(evn.res_norm < ev.res_norm)) {
        result.refinement_stagnated = true;
        break;
      }
      result.refinement_stagnated = false;
      X = std::move(Xn);
      ev = std::move(evn);
      ++result.newton_iterations;
    }
  }
  if (!have_eig) {  // no Schur form of the closed loop from the Newton pass
    Eigen::EigenSolver<Mat> es(ev.F, false);
    eig = es.eigenvalues();
  }
  result.X = X;
  result.K = ev.K;
  const double xnorm = X.norm();
  result.rel_residual = xnorm > 0.0 ? ev.res_norm / xnorm : ev.res_norm;
  result.backward_error = ev.term_norm > 0.0 ? ev.res_norm / ev.term_norm : ev.res_norm;
  bool stable;
  char buf[200];
  if (discrete) {
    result.closed_loop_spectral_radius = eig.size() ? eig.cwiseAbs().maxCoeff() : 0.0;
    stable = result.closed_loop_spectral_radius < 1.0 - options.stability_tolerance;
    std::snprintf(buf, sizeof buf, "closed-loop spectral radius %.6g", result.closed_loop_spectral_radius);
  } else {
    result.closed_loop_spectral_abscissa = eig.size() ? eig.real().maxCoeff() : 0.0;
    stable = result.closed_loop_spectral_abscissa < -options.stability_tolerance;
    std::snprintf(buf, sizeof buf, "closed-loop spectral abscissa %.6g", result.closed_loop_spectral_abscissa);
  }
  if (discrete && !ev.ok) {
    result.status = Status::kNoStabilizingSolution;
    result.message = "R + BᵀXB is singular at the computed X";
  } else if (!stable || !std::isfinite(result.rel_residual)) {
    result.status = Status::kNoStabilizingSolution;
    result.message = std::string("the computed solution is not stabilising: ") + buf;
  } else if (MeetsTolerance(result, options.rel_residual_tolerance, options)) {
    result.status = Status::kSolved;
    result.message = buf;
  } else {
    result.status = Status::kSolvedInaccurate;
    std::snprintf(buf, sizeof buf, "relative residual %.3g > %.3g and backward error %.3g > %.3g", result.rel_residual,
                  options.rel_residual_tolerance, result.backward_error, options.backward_error_tolerance);
    result.message = buf;
  }
  return result;
}

int Rank(const RiccatiResult& r) {
  switch (r.status) {
    case Status::kSolved:
      return 0;
    case Status::kSolvedInaccurate:
      return 1;
    case Status::kNoStabilizingSolution:
      return r.X.size() ? 2 : 3;
    default:
      return 4;
  }
}

RiccatiResult Solve(const Equation& eq, const RiccatiOptions& options, bool discrete) {
  Eigen::LLT<Mat> r_llt;
  if (!discrete) r_llt.compute(eq.R);
  RiccatiResult best;
  bool have_best = false;
  int passes = 0;
  // Configurations: unbalanced, then (when options.balance) balanced, until
  // a result meets options.rel_residual_target. Balancing is decisive for
  // CAREX 4.4 (‖A‖ ≈ 6e11) but costs accuracy on DAREX 2.5 and CAREX 2.7, so
  // it comes first only when it shrinks the Hamiltonian by more than
  // options.balance_first_ratio (measured by ‖Â‖_F + 2√(‖Ĝ‖_F‖Q̂‖_F), the
  // smallest ‖Â‖ + ρ‖Ĝ‖ + ‖Q̂‖/ρ over ρ).
  // The search also ends early when a result is kSolved (within
  // options.rel_residual_tolerance) and its Newton refinement stagnated: the
  // accuracy is then limited by the conditioning of the equation, not by the
  // Schur stage that started it (CAREX 4.4: each further pass costs a
  // 2n×2n Schur form and none gets below the first).
  std::vector<Prepared> configs;
  configs.push_back(Prepare(eq, r_llt, discrete, false));
  if (options.balance) {
    configs.push_back(Prepare(eq, r_llt, discrete, true));
    auto size = [](const Prepared& p) { return p.A.norm() + 2.0 * std::sqrt(p.G.norm() * p.Q.norm()); };
    if (size(configs[0]) > options.balance_first_ratio * size(configs[1])) std::swap(configs[0], configs[1]);
  }
  bool done = false;
  for (const Prepared& pr : configs) {
    const bool balanced = !(pr.d.array() == 1.0).all();
    // Scaling ρ: a heuristic first; while the refined result does not meet
    // the target and ‖X‖_F/ρ is outside [1e-2, 1e2], another pass with ρ = ‖X‖_F.
    double rho = 1.0;
    if (options.scale) {
      const double qn = pr.Q.norm(), gn = pr.G.norm();
      if (!discrete) {
        if (qn > 0.0 && gn > 0.0) rho = std::sqrt(qn / gn);
      } else {
        const double rn = pr.R.norm(), bn = pr.B.norm();
        if (qn > 0.0 && rn > 0.0 && bn > 0.0) rho = std::sqrt(qn * rn) / (bn * bn);
      }
    }
    for (int pass = 0; pass < options.max_scaling_passes; ++pass) {
      SubspaceStage st = SchurStage(eq, pr, discrete, rho);
      ++passes;
      const bool stage_ok = st.ok;
      const double ratio = st.ok ? st.scaled_norm / rho : 0.0;
      const double next_rho = st.scaled_norm;
      RiccatiResult r = RefineAndAssess(eq, r_llt, pr.d, options, discrete, std::move(st));
      r.balanced = balanced;
      if (!have_best || Rank(r) < Rank(best) || (Rank(r) == Rank(best) && r.rel_residual < best.rel_residual)) {
        best = std::move(r);
        have_best = true;
      }
      done = best.status == Status::kSolved &&
             (MeetsTolerance(best, options.rel_residual_target, options) || best.refinement_stagnated);
      if (done || !options.scale) break;
      if (!stage_ok) {
        if (rho == 1.0) break;
        rho = 1.0;  // retry unscaled
        continue;
      }
      if (!(ratio > 0.0) || (ratio >= 1e-2 && ratio <= 1e2)) break;
      rho = next_rho;
    }
    if (done) break;
  }
  best.scaling_passes = passes;
  best.method = discrete ? "DARE: extended symplectic pencil, QR compression, Cayley transform, ordered real Schur "
                           "(Concord block swaps), Hewer-Newton refinement"
                         : "CARE: ordered real Schur of the Hamiltonian (Concord block swaps), Kleinman-Newton "
                           "refinement";
  return best;
}

RiccatiResult Run(const char* who, const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B,
                  const Eigen::Ref<const Mat>& Q, const Eigen::Ref<const Mat>& R, const Eigen::Ref<const Mat>& S,
                  const Eigen::Ref<const Mat>& E, const RiccatiOptions& options, bool discrete) {
  const Clock::time_point start = Clock::now();
  const Equation eq = CheckEquation(who, A, B, Q, R, S, E, options, discrete);
  RiccatiResult result = Solve(eq, options, discrete);
  result.solve_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace

Status RiccatiOptions::Validate(std::string* why) const {
  return models::OptionsCheck("RiccatiOptions", why)
      .IntAtLeast("max_newton_iterations", max_newton_iterations, 0)
      .IntAtLeast("max_scaling_passes", max_scaling_passes, 1)
      .NonNegative("newton_step_tolerance", newton_step_tolerance)
      .NonNegative("rel_residual_tolerance", rel_residual_tolerance)
      .NonNegative("rel_residual_target", rel_residual_target)
      .AtLeast("balance_first_ratio", balance_first_ratio, 1.0)
      .IntAtLeast("extended_precision_max_n", extended_precision_max_n, 0)
      .NonNegative("backward_error_tolerance", backward_error_tolerance)
      .InRange("stability_tolerance", stability_tolerance, 0.0, true, 1.0, false)
      .NonNegative("symmetry_tolerance", symmetry_tolerance)
      .NonNegative("singular_e_tolerance", singular_e_tolerance)
      .status();
}

std::string RiccatiResult::Summary() const {
  const bool discrete = !std::isnan(closed_loop_spectral_radius);
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%s n=%ld: %s, rel residual %.3g, %s %.6g, accuracy estimate %.3g, %d Newton step(s), %.3g s%s%s",
                discrete ? "DARE" : "CARE", static_cast<long>(X.rows()), std::string(StatusName(status)).c_str(),
                rel_residual, discrete ? "closed-loop spectral radius" : "closed-loop spectral abscissa",
                discrete ? closed_loop_spectral_radius : closed_loop_spectral_abscissa, accuracy_estimate,
                newton_iterations, solve_time_s, message.empty() ? "" : " — ", message.c_str());
  return buf;
}

RiccatiResult SolveContinuousAlgebraicRiccati(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B,
                                              const Eigen::Ref<const Mat>& Q, const Eigen::Ref<const Mat>& R,
                                              const Eigen::Ref<const Mat>& S, const Eigen::Ref<const Mat>& E,
                                              const RiccatiOptions& options) {
  return Run("SolveContinuousAlgebraicRiccati", A, B, Q, R, S, E, options, false);
}

RiccatiResult SolveContinuousAlgebraicRiccati(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B,
                                              const Eigen::Ref<const Mat>& Q, const Eigen::Ref<const Mat>& R,
                                              const RiccatiOptions& options) {
  return Run("SolveContinuousAlgebraicRiccati", A, B, Q, R, Mat(), Mat(), options, false);
}

RiccatiResult SolveDiscreteAlgebraicRiccati(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B,
                                            const Eigen::Ref<const Mat>& Q, const Eigen::Ref<const Mat>& R,
                                            const Eigen::Ref<const Mat>& S, const Eigen::Ref<const Mat>& E,
                                            const RiccatiOptions& options) {
  return Run("SolveDiscreteAlgebraicRiccati", A, B, Q, R, S, E, options, true);
}

RiccatiResult SolveDiscreteAlgebraicRiccati(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B,
                                            const Eigen::Ref<const Mat>& Q, const Eigen::Ref<const Mat>& R,
                                            const RiccatiOptions& options) {
  return Run("SolveDiscreteAlgebraicRiccati", A, B, Q, R, Mat(), Mat(), options, true);
}

Mat ContinuousRiccatiResidual(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B,
                              const Eigen::Ref<const Mat>& Q, const Eigen::Ref<const Mat>& R,
                              const Eigen::Ref<const Mat>& S, const Eigen::Ref<const Mat>& E,
                              const Eigen::Ref<const Mat>& X) {
  const char* who = "ContinuousRiccatiResidual";
  const Eigen::Index n = A.rows(), m = B.cols();
  ExpectSize(who, "A", A, n, n);
  ExpectSize(who, "B", B, n, m);
  ExpectSize(who, "Q", Q, n, n);
  ExpectSize(who, "R", R, m, m);
  ExpectSize(who, "X", X, n, n);
  if (S.size() > 0) ExpectSize(who, "S", S, n, m);
  if (E.size() > 0) ExpectSize(who, "E", E, n, n);
  const Mat Em = E.size() > 0 ? Mat(E) : Mat::Identity(n, n);
  const Mat Sm = S.size() > 0 ? Mat(S) : Mat::Zero(n, m);
  const Mat M1 = Em.transpose() * X * B + Sm;
  return A.transpose() * X * Em + Em.transpose() * X * A - M1 * R.partialPivLu().solve(M1.transpose()) + Q;
}

Mat DiscreteRiccatiResidual(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B,
                            const Eigen::Ref<const Mat>& Q, const Eigen::Ref<const Mat>& R,
                            const Eigen::Ref<const Mat>& S, const Eigen::Ref<const Mat>& E,
                            const Eigen::Ref<const Mat>& X) {
  const char* who = "DiscreteRiccatiResidual";
  const Eigen::Index n = A.rows(), m = B.cols();
  ExpectSize(who, "A", A, n, n);
  ExpectSize(who, "B", B, n, m);
  ExpectSize(who, "Q", Q, n, n);
  ExpectSize(who, "R", R, m, m);
  ExpectSize(who, "X", X, n, n);
  if (S.size() > 0) ExpectSize(who, "S", S, n, m);
  if (E.size() > 0) ExpectSize(who, "E", E, n, n);
  const Mat Em = E.size() > 0 ? Mat(E) : Mat::Identity(n, n);
  const Mat Sm = S.size() > 0 ? Mat(S) : Mat::Zero(n, m);
  const Mat M1 = A.transpose() * X * B + Sm;
  const Mat Rt = R + B.transpose() * X * B;
  return A.transpose() * X * A - Em.transpose() * X * Em - M1 * Rt.partialPivLu().solve(M1.transpose()) + Q;
}

}  // namespace concord::design
