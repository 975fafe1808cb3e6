// concord.riccati: care/dare (design/riccati.h) and the LQR gains behind
// concord.lqr/dlqr (design/lqr.h). The solves release the GIL.

#include <pybind11/stl.h>

#include "bindings.h"
#include "concord/design/lqr.h"
#include "concord/design/riccati.h"
#include "concord/problems/command_line_contract.h"
#include "numpy_args.h"

namespace concord::python {
namespace {

// A CARE/DARE solution as Python sees it: the library's result and the
// equation's kind, with the status as `concord riccati` prints it.
struct RiccatiSolution {
  design::RiccatiResult r;
  bool discrete = false;
  // The closed-loop check: Re λ < 0 (CARE) or |λ| < 1 (DARE) for E⁻¹(A − BK).
  bool closed_loop_stable() const {
    return discrete ? r.closed_loop_spectral_radius < 1.0 : r.closed_loop_spectral_abscissa < 0.0;
  }
};

// The optional S (n×m) and E (n×n): None means S = 0, E = I (empty matrices for the library).
struct Optional {
  std::unique_ptr<MatrixArg> arg;
  Eigen::MatrixXd empty;
  Eigen::Ref<const Eigen::MatrixXd> ref() const {
    return arg ? Eigen::Ref<const Eigen::MatrixXd>(arg->ref()) : Eigen::Ref<const Eigen::MatrixXd>(empty);
  }
};
Optional OptionalArg(py::handle obj, const char* name, long rows, long cols) {
  Optional o;
  if (!obj.is_none()) o.arg = std::make_unique<MatrixArg>(obj, name, rows, cols);
  return o;
}

struct RiccatiArgs {
  MatrixArg A, B, Q, R;
  Optional S, E;
  RiccatiArgs(py::handle a, py::handle b, py::handle q, py::handle r, py::handle s, py::handle e)
      : A(a, "A"),
        B(b, "B", A.rows()),
        Q(q, "Q", A.rows(), A.rows()),
        R(r, "R", B.cols(), B.cols()),
        S(OptionalArg(s, "S", A.rows(), B.cols())),
        E(OptionalArg(e, "E", A.rows(), A.rows())) {
    if (A.rows() != A.cols())
      throw ArgValueError("A must be square (n×n), got " + std::to_string(A.rows()) + "×" + std::to_string(A.cols()));
    if (A.rows() == 0) throw ArgValueError("A must be at least 1×1, got 0×0");
  }
};

RiccatiSolution Solve(bool discrete, py::handle a, py::handle b, py::handle q, py::handle r, py::handle s,
                      py::handle e) {
  const RiccatiArgs args(a, b, q, r, s, e);
  RiccatiSolution out;
  out.discrete = discrete;
  py::gil_scoped_release release;
  out.r = discrete ? design::SolveDiscreteAlgebraicRiccati(args.A.ref(), args.B.ref(), args.Q.ref(), args.R.ref(),
                                                           args.S.ref(), args.E.ref())
                   : design::SolveContinuousAlgebraicRiccati(args.A.ref(), args.B.ref(), args.Q.ref(), args.R.ref(),
                                                             args.S.ref(), args.E.ref());
  return out;
}

py::object MatrixOrNone(const Eigen::MatrixXd& M) { return M.size() ? py::object(ToNumpy(M)) : py::none(); }

py::dict SolutionDict(const RiccatiSolution& s) {
  py::dict d;
  d["kind"] = s.discrete ? "dare" : "care";
  d["status"] = std::string(problems::StatusWordRiccati(s.r.status));
  d["X"] = MatrixOrNone(s.r.X);
  d["K"] = MatrixOrNone(s.r.K);
  d["rel_residual"] = s.r.rel_residual;
  d["backward_error"] = s.r.backward_error;
  d["accuracy_estimate"] = s.r.accuracy_estimate;
  d["closed_loop_stable"] = s.closed_loop_stable();
  if (s.discrete)
    d["closed_loop_spectral_radius"] = s.r.closed_loop_spectral_radius;
  else
    d["closed_loop_spectral_abscissa"] = s.r.closed_loop_spectral_abscissa;
  d["newton_iterations"] = s.r.newton_iterations;
  d["solve_time_s"] = s.r.solve_time_s;
  d["method"] = s.r.method;
  d["message"] = s.r.message;
  return d;
}

struct LqrSolution {
  design::LqrResult r;
  bool discrete = false;
};

LqrSolution Lqr(bool discrete, py::handle a, py::handle b, py::handle q, py::handle r, py::handle n) {
  const RiccatiArgs args(a, b, q, r, n, py::none());
  LqrSolution out;
  out.discrete = discrete;
  py::gil_scoped_release release;
  out.r = discrete
              ? design::DiscreteLinearQuadraticRegulator(args.A.ref(), args.B.ref(), args.Q.ref(), args.R.ref(),
                                                         args.S.ref())
              : design::LinearQuadraticRegulator(args.A.ref(), args.B.ref(), args.Q.ref(), args.R.ref(), args.S.ref());
  return out;
}

}  // namespace

void BindRiccati(py::module_& m) {
  py::module_ r = m.def_submodule("riccati", "Algebraic Riccati equations (CARE, DARE) with status and checks");
  py::class_<RiccatiSolution>(r, "RiccatiSolution",
                              "The solution X with the status, the residuals and the closed-loop check")
      .def_property_readonly("kind", [](const RiccatiSolution& s) { return s.discrete ? "dare" : "care"; })
      .def_property_readonly(
          "status", [](const RiccatiSolution& s) { return std::string(problems::StatusWordRiccati(s.r.status)); })
      .def_property_readonly("solved", [](const RiccatiSolution& s) { return s.r.status == Status::kSolved; })
      .def_property_readonly("X", [](const RiccatiSolution& s) { return MatrixOrNone(s.r.X); })
      .def_property_readonly("K", [](const RiccatiSolution& s) { return MatrixOrNone(s.r.K); })
      .def_property_readonly("rel_residual", [](const RiccatiSolution& s) { return s.r.rel_residual; })
      .def_property_readonly("backward_error", [](const RiccatiSolution& s) { return s.r.backward_error; })
      .def_property_readonly("accuracy_estimate", [](const RiccatiSolution& s) { return s.r.accuracy_estimate; })
      .def_property_readonly("closed_loop_stable", &RiccatiSolution::closed_loop_stable)
      .def_property_readonly("closed_loop_spectral_abscissa",
                             [](const RiccatiSolution& s) { return s.r.closed_loop_spectral_abscissa; })
      .def_property_readonly("closed_loop_spectral_radius",
                             [](const RiccatiSolution& s) { return s.r.closed_loop_spectral_radius; })
      .def_property_readonly("solve_time_s", [](const RiccatiSolution& s) { return s.r.solve_time_s; })
      .def_property_readonly("message", [](const RiccatiSolution& s) { return s.r.message; })
      .def("to_dict", &SolutionDict)
      .def("__repr__",
           [](const RiccatiSolution& s) { return "<concord.riccati.RiccatiSolution " + s.r.Summary() + ">"; });

  r.def(
      "care",
      [](py::handle A, py::handle B, py::handle Q, py::handle R, py::handle S, py::handle E) {
        return Solve(false, A, B, Q, R, S, E);
      },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("S") = py::none(), py::arg("E") = py::none(),
      "Stabilising solution of AᵀXE + EᵀXA − (EᵀXB + S)R⁻¹(BᵀXE + Sᵀ) + Q = 0 (scipy's "
      "solve_continuous_are convention). Returns a RiccatiSolution; a problem without a stabilising "
      "solution is a status, not an exception.");
  r.def(
      "dare",
      [](py::handle A, py::handle B, py::handle Q, py::handle R, py::handle S, py::handle E) {
        return Solve(true, A, B, Q, R, S, E);
      },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("S") = py::none(), py::arg("E") = py::none(),
      "Stabilising solution of AᵀXA − EᵀXE − (AᵀXB + S)(R + BᵀXB)⁻¹(BᵀXA + Sᵀ) + Q = 0 (scipy's "
      "solve_discrete_are convention). Returns a RiccatiSolution.");

  py::class_<LqrSolution>(r, "_LqrSolution")
      .def_property_readonly("status",
                             [](const LqrSolution& s) { return std::string(problems::StatusWordRiccati(s.r.status)); })
      .def_property_readonly("K", [](const LqrSolution& s) { return MatrixOrNone(s.r.K); })
      .def_property_readonly("P", [](const LqrSolution& s) { return MatrixOrNone(s.r.P); })
      .def_property_readonly("riccati", [](const LqrSolution& s) {
        return RiccatiSolution{s.r.riccati, s.discrete};
      });
  r.def(
      "_lqr",
      [](py::handle A, py::handle B, py::handle Q, py::handle R, py::handle N) { return Lqr(false, A, B, Q, R, N); },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("N") = py::none());
  r.def(
      "_dlqr",
      [](py::handle A, py::handle B, py::handle Q, py::handle R, py::handle N) { return Lqr(true, A, B, Q, R, N); },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("N") = py::none());
}

}  // namespace concord::python
