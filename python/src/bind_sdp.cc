// concord.sdp.solve: an SDP in the SDPA convention (design/sdp_problem.h),
// from an SDPA sparse file (design/sdpa_format.h, as `concord sdp`) or from
// numpy blocks, solved by design::SolveSdp with the GIL released.
//
//   minimise cᵀx  s.t.  Σ_i x_i F_i − F_0 ⪰ 0      (SDPA "primal", SDPLIB)

#include <pybind11/stl.h>

#include <cmath>

#include "bindings.h"
#include "concord/design/sdp_solver.h"
#include "concord/design/sdpa_format.h"
#include "concord/problems/command_line_contract.h"
#include "numpy_args.h"

namespace concord::python {
namespace {

struct SdpSolution {
  design::SdpResult r;
};

py::list Blocks(const std::vector<Eigen::MatrixXd>& blocks) {
  py::list out;
  for (const Eigen::MatrixXd& b : blocks) out.append(ToNumpy(b));
  return out;
}

py::object FiniteOrNone(double x) { return std::isfinite(x) ? py::object(py::float_(x)) : py::none(); }

// The infeasibility certificate as `concord sdp --json` prints it, or None.
py::object Certificate(const design::SdpResult& r) {
  py::dict c;
  if (r.status == Status::kDualInfeasible) {
    c["kind"] = "dual_infeasible";
    c["d"] = ToNumpyVector(r.dual_infeasibility_certificate);
    return c;
  }
  if (r.status == Status::kPrimalInfeasible) {
    c["kind"] = "primal_infeasible";
    c["X"] = Blocks(r.primal_infeasibility_certificate);
    return c;
  }
  return py::none();
}

py::dict SolutionDict(const SdpSolution& s) {
  const design::SdpResult& r = s.r;
  py::dict d;
  d["status"] = std::string(problems::StatusWordSdp(r.status));
  d["x"] = ToNumpyVector(Eigen::VectorXd(r.y));
  d["objective"] = FiniteOrNone(r.primal_objective);
  d["dual_objective"] = FiniteOrNone(r.dual_objective);
  d["dimacs"] =
      r.dimacs_valid ? py::object(ToNumpyVector(Eigen::Map<const Eigen::VectorXd>(r.dimacs.err, 6))) : py::none();
  d["iterations"] = r.iterations;
  d["phase1_iterations"] = r.phase1_iterations;
  d["barrier_updates"] = r.outer_iterations;
  d["solve_time_s"] = r.solve_time_s;
  d["ipopt_status"] = r.ipopt_status_name;
  d["message"] = r.message;
  d["certificate"] = Certificate(r);
  return d;
}

// One block of F_i from numpy: an n×n symmetric matrix (a dense block) or a
// 1-D array of n numbers (a diagonal, LP block).
void AddBlock(py::handle obj, const std::string& name, int i, int b, std::vector<int>& sizes, design::SdpMatrix& F) {
  py::array a = py::module_::import("numpy").attr("asarray")(obj);
  if (a.ndim() == 1) {
    const Eigen::VectorXd d = VectorArg(obj, name);
    const int n = static_cast<int>(d.size());
    if (i == 0) sizes.push_back(-n);
    if (sizes[b] != -n)
      throw ArgValueError(name + " must be a diagonal block of " + std::to_string(-sizes[b]) + " entries (as block " +
                          std::to_string(b) + " of F[0]), got " + std::to_string(n));
    for (int k = 0; k < n; ++k)
      if (d[k] != 0.0) F.entries.push_back({b, k, k, d[k]});
    return;
  }
  const long want = i == 0 ? -1 : (sizes[b] > 0 ? sizes[b] : -2);
  if (want == -2)
    throw ArgValueError(name + " must be a 1-D array (block " + std::to_string(b) +
                        " of F[0] is a diagonal block), got a matrix");
  const MatrixArg M(obj, name, want, want);
  if (M.rows() != M.cols())
    throw ArgValueError(name + " must be square, got " + std::to_string(M.rows()) + "×" + std::to_string(M.cols()));
  const int n = static_cast<int>(M.rows());
  if (i == 0) sizes.push_back(n);
  const auto A = M.ref();
  const double scale = std::max(1.0, A.cwiseAbs().maxCoeff());
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r <= c; ++r) {
      if (std::abs(A(r, c) - A(c, r)) > 1e-12 * scale)
        throw ArgValueError(name + " must be symmetric, got entries [" + std::to_string(r) + ", " + std::to_string(c) +
                            "] and [" + std::to_string(c) + ", " + std::to_string(r) + "] that differ");
      if (A(r, c) != 0.0) F.entries.push_back({b, r, c, A(r, c)});
    }
  }
}

design::SdpProblem FromNumpy(py::handle c_obj, py::handle F_obj) {
  design::SdpProblem p;
  p.c = VectorArg(c_obj, "c");
  const int m = static_cast<int>(p.c.size());
  if (m < 1) throw ArgValueError("c must have at least one entry (m ≥ 1), got 0");
  if (!py::isinstance<py::sequence>(F_obj) || py::isinstance<py::str>(F_obj))
    throw ArgTypeError("F must be a list [F_0, F_1, …, F_m] of block lists");
  const py::sequence F = py::reinterpret_borrow<py::sequence>(F_obj);
  if (static_cast<int>(F.size()) != m + 1)
    throw ArgValueError("F must hold m + 1 = " + std::to_string(m + 1) + " matrices F_0 … F_m (m = len(c)), got " +
                        std::to_string(F.size()));
  for (int i = 0; i <= m; ++i) {
    const std::string name = "F[" + std::to_string(i) + "]";
    py::object Fi = F[i];
    // One block may be given as the matrix itself instead of a one-element list.
    py::array probe;
    bool single = false;
    if (!py::isinstance<py::list>(Fi) && !py::isinstance<py::tuple>(Fi)) {
      single = true;
    } else {
      const py::sequence s = py::reinterpret_borrow<py::sequence>(Fi);
      single = s.size() > 0 && !py::isinstance<py::list>(s[0]) && !py::isinstance<py::tuple>(s[0]) &&
               !py::isinstance<py::array>(s[0]);
    }
    py::list blocks;
    if (single)
      blocks.append(Fi);
    else
      blocks = py::list(Fi);
    if (i > 0 && static_cast<int>(blocks.size()) != p.num_blocks())
      throw ArgValueError(name + " must have " + std::to_string(p.num_blocks()) + " blocks (as F[0]), got " +
                          std::to_string(blocks.size()));
    if (i == 0 && blocks.size() == 0) throw ArgValueError("F[0] must have at least one block, got none");
    design::SdpMatrix Fm;
    for (int b = 0; b < static_cast<int>(blocks.size()); ++b)
      AddBlock(blocks[b], name + "[" + std::to_string(b) + "]", i, b, p.block_sizes, Fm);
    Fm.Canonicalize();  // the order ReadSdpaFile leaves them in: the same data, the same solve
    p.F.push_back(std::move(Fm));
  }
  p.Validate();  // std::invalid_argument → ValueError
  return p;
}

SdpSolution SolveProblem(const design::SdpProblem& p) {
  SdpSolution s;
  py::gil_scoped_release release;
  s.r = design::SolveSdp(p);
  return s;
}

}  // namespace

void BindSdp(py::module_& m) {
  py::module_ s = m.def_submodule("sdp", "Semidefinite programs in the SDPA convention (SDPLIB)");
  py::class_<SdpSolution>(s, "SdpSolution", "Status, x, both objectives and the DIMACS errors")
      .def_property_readonly("status",
                             [](const SdpSolution& x) { return std::string(problems::StatusWordSdp(x.r.status)); })
      .def_property_readonly("x", [](const SdpSolution& x) { return ToNumpyVector(Eigen::VectorXd(x.r.y)); })
      .def_property_readonly("objective", [](const SdpSolution& x) { return FiniteOrNone(x.r.primal_objective); })
      .def_property_readonly("dual_objective", [](const SdpSolution& x) { return FiniteOrNone(x.r.dual_objective); })
      .def_property_readonly(
          "dimacs",
          [](const SdpSolution& x) {
            return x.r.dimacs_valid ? py::object(ToNumpyVector(Eigen::Map<const Eigen::VectorXd>(x.r.dimacs.err, 6)))
                                    : py::none();
          })
      .def_property_readonly("Z", [](const SdpSolution& x) { return Blocks(x.r.Z); })
      .def_property_readonly("X", [](const SdpSolution& x) { return Blocks(x.r.X); })
      .def_property_readonly("iterations", [](const SdpSolution& x) { return x.r.iterations; })
      .def_property_readonly("certificate", [](const SdpSolution& x) { return Certificate(x.r); })
      .def_property_readonly("solve_time_s", [](const SdpSolution& x) { return x.r.solve_time_s; })
      .def_property_readonly("message", [](const SdpSolution& x) { return x.r.message; })
      .def("to_dict", &SolutionDict)
      .def("__repr__", [](const SdpSolution& x) { return "<concord.sdp.SdpSolution " + x.r.Summary() + ">"; });

  s.def(
      "solve",
      [](py::object source, py::object c, py::object F) {
        if (!source.is_none()) {
          if (!c.is_none() || !F.is_none()) throw ArgValueError("solve takes either a path or c and F, not both");
          if (!py::isinstance<py::str>(source) && !py::hasattr(source, "__fspath__"))
            throw ArgTypeError("path must be a str or os.PathLike (an SDPA sparse file), got " +
                               std::string(py::str(source.get_type().attr("__name__"))));
          const std::string path = py::str(py::module_::import("os").attr("fspath")(source));
          design::SdpProblem p;
          {
            py::gil_scoped_release release;
            p = design::ReadSdpaFile(path);
          }
          return SolveProblem(p);
        }
        if (c.is_none() || F.is_none()) throw ArgValueError("solve needs a path, or both c and F");
        return SolveProblem(FromNumpy(c, F));
      },
      py::arg("path") = py::none(), py::kw_only(), py::arg("c") = py::none(), py::arg("F") = py::none(),
      "solve(path) reads an SDPA sparse file (.dat-s) as `concord sdp`; solve(c=c, F=[F0, F1, …, Fm]) takes "
      "numpy data: each F_i a list of blocks (n×n symmetric matrices, or 1-D arrays for diagonal blocks). "
      "Minimises cᵀx s.t. Σ x_i F_i − F_0 ⪰ 0. Returns an SdpSolution; infeasible or failed solves are statuses.");
}

}  // namespace concord::python
