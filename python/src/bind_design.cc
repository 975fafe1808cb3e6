// concord.gains (the typed gains of the gains contract, gains/gains.h, read
// and written by the one reader and writer the command line uses),
// concord.design (the designers `concord design` dispatches to,
// problems/scenario_registry.h) and the simulators behind concord.simulate.
// The designs and simulations release the GIL.

#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "bindings.h"
#include "concord/design/gains_writer.h"
#include "concord/gains/gains_file.h"
#include "concord/io/input_file.h"
#include "concord/io/output_folder.h"
#include "concord/problems/interrupt.h"
#include "concord/problems/problem_loader.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/scenario_registry.h"
#include "numpy_args.h"

namespace concord::python {
namespace {

py::object JsonToPython(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

py::dict ProvenanceDict(const gains::Provenance& p) {
  py::dict d;
  d["problem"] = p.problem;
  d["problem_source"] = p.problem_source;
  d["concord_version"] = p.concord_version;
  d["created_utc"] = p.created_utc;
  return d;
}

py::dict CertificateDict(const gains::CertificateCheck& c) {
  py::dict d;
  d["passed"] = c.passed;
  d["names"] = c.names;
  d["margins"] = c.margins;
  d["worst"] = c.worst;
  d["field"] = c.field;
  d["message"] = c.message;
  return d;
}

py::array_t<std::complex<double>> ComplexVector(const Eigen::VectorXcd& v) {
  py::array_t<std::complex<double>> out(static_cast<py::ssize_t>(v.size()));
  auto w = out.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = v[i];
  return out;
}

template <class Gains>
[[noreturn]] void ThrowReadError(const gains::GainsReadResult<Gains>& r, const std::string& path) {
  throw py::value_error("gains file '" + path + "': " + gains::GainsStatusWord(r.status) +
                        (r.field.empty() ? "" : " at " + r.field) + ": " + r.message);
}

// Reads the file within the readers' limits (io::ReadInputFile: InputError →
// ValueError), then lets the one reader tell the kind: a Chapter 6 file, else
// a Chapter 2 one (whose refusal is then the message). No JSON is parsed here.
py::object LoadGains(const std::string& path) {
  const std::string text = io::ReadInputFile(path, "gains file");
  gains::GainsReadResult<gains::LqrConsensusGains> lqr;
  gains::GainsReadResult<gains::IsmcGains> ismc;
  {
    py::gil_scoped_release release;
    lqr = gains::ParseLqrConsensusGains(text);
    if (lqr.status == gains::GainsStatus::kWrongKind) ismc = gains::ParseIsmcGains(text);
  }
  if (lqr.status != gains::GainsStatus::kWrongKind) {
    if (!lqr.certified()) ThrowReadError(lqr, path);
    return py::cast(lqr.gains);
  }
  if (!ismc.certified()) ThrowReadError(ismc, path);
  return py::cast(ismc.gains);
}

// A problem from a path or from text (JSON of a dict), with --set overrides.
struct DesignOutput {
  int exit_code = 1;
  py::object report, gains;
  std::string controller_kind;
};

DesignOutput Design(const std::string& source, bool is_path, const std::vector<std::string>& sets,
                    const std::string& expected_kind, const std::string& gains_path, const std::string& export_sdpa) {
  problems::DesignOutcome outcome;
  std::string kind;
  {
    py::gil_scoped_release release;
    const problems::Problem problem = LoadProblem(source, is_path, sets);
    kind = problem.controller_kind;
    if (!expected_kind.empty() && kind != expected_kind)
      throw std::invalid_argument("problem: controller.kind must be '" + expected_kind + "' for this design, got '" +
                                  kind + "'");
    const problems::Designer* designer = problems::FindDesigner(kind);
    if (designer == nullptr)
      throw std::invalid_argument("problem: controller kind '" + kind +
                                  "' has no designer (concord design refuses it too)");
    problems::DesignRequest request;
    request.problem = &problem;
    request.gains_path = gains_path;
    request.export_sdpa_path = export_sdpa;
    request.json = true;
    outcome = (*designer)(request);
  }
  DesignOutput out;
  out.exit_code = outcome.exit_code;
  out.report = JsonToPython(outcome.report);
  out.controller_kind = kind;
  out.gains = py::none();
  if (!outcome.gains.is_null()) {
    const std::string text = outcome.gains.dump();
    if (kind == gains::kLqrConsensusKind) {
      auto r = gains::ParseLqrConsensusGains(text);
      if (!r.certified()) ThrowReadError(r, "<design>");
      out.gains = py::cast(r.gains);
    } else if (kind == gains::kIsmcKind) {
      auto r = gains::ParseIsmcGains(text);
      if (!r.certified()) ThrowReadError(r, "<design>");
      out.gains = py::cast(r.gains);
    }
  }
  return out;
}

// catch_interrupt (the caller is on the main thread): SIGINT stops the run
// at its next step as on the command line; the results folder is then
// consistent and the third element says so (concord.simulate raises
// KeyboardInterrupt).
py::tuple Simulate(const std::string& source, bool is_path, const std::vector<std::string>& sets,
                   const std::string& gains_path, const std::string& out_dir, bool catch_interrupt) {
  problems::SimulateOutcome outcome;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::optional<problems::ScopedInterruptHandler> on_sigint;
    if (catch_interrupt) on_sigint.emplace();
    const problems::Problem problem = LoadProblem(source, is_path, sets);
    const problems::Simulator* simulator = problems::FindSimulator(problem.controller_kind);
    if (simulator == nullptr)
      throw std::invalid_argument("problem: controller kind '" + problem.controller_kind +
                                  "' has no simulator (concord simulate refuses it too)");
    if (!gains_path.empty() && !std::ifstream(gains_path))
      throw std::invalid_argument("gains: cannot read the gains file '" + gains_path + "'");
    io::CreateOutputFolder(out_dir, "results folder");
    problems::ProgressReporter progress = problems::ProgressReporter::Automatic(/*json=*/true);
    problems::SimulateRequest request;
    request.problem = &problem;
    request.gains_path = gains_path;
    request.out_dir = out_dir;
    request.json = true;
    request.progress = &progress;
    outcome = (*simulator)(request);
    progress.End();
    interrupted = catch_interrupt && problems::InterruptRequested();
    if (catch_interrupt) problems::ClearInterrupt();
  }
  return py::make_tuple(outcome.exit_code, JsonToPython(outcome.summary), interrupted);
}

}  // namespace

problems::Problem LoadProblem(const std::string& source, bool is_path, const std::vector<std::string>& sets) {
  return is_path ? problems::LoadProblemFile(source, sets) : problems::LoadProblemString(source, sets, "<dict>");
}

void BindDesign(py::module_& m) {
  py::module_ g = m.def_submodule("gains", "The typed gains of the gains contract (docs/gains_format.md)");
  py::class_<gains::IsmcGains>(g, "IsmcGains", "Chapter 2: event-triggered ISMC gains certified by Theorem 2.1")
      .def_property_readonly("controller_kind", [](const gains::IsmcGains&) { return gains::kIsmcKind; })
      .def_property_readonly("num_agents", [](const gains::IsmcGains& x) { return x.num_agents; })
      .def_property_readonly("K", [](const gains::IsmcGains& x) { return ToNumpy(x.K); })
      .def_property_readonly("Psi", [](const gains::IsmcGains& x) { return ToNumpy(x.Psi); })
      .def_property_readonly("M", [](const gains::IsmcGains& x) { return ToNumpy(x.M); })
      .def_property_readonly("epsilon", [](const gains::IsmcGains& x) { return x.epsilon; })
      .def_property_readonly("tau_max", [](const gains::IsmcGains& x) { return x.tau_max; })
      .def_property_readonly("gamma", [](const gains::IsmcGains& x) { return x.gamma; })
      .def_property_readonly("condition", [](const gains::IsmcGains& x) { return gains::ConditionName(x.condition); })
      .def_property_readonly("A", [](const gains::IsmcGains& x) { return ToNumpy(x.A); })
      .def_property_readonly("Ad", [](const gains::IsmcGains& x) { return ToNumpy(x.Ad); })
      .def_property_readonly("B", [](const gains::IsmcGains& x) { return ToNumpy(x.B); })
      .def_property_readonly("D", [](const gains::IsmcGains& x) { return ToNumpy(x.D); })
      .def_property_readonly("lambdas", [](const gains::IsmcGains& x) { return x.lambdas; })
      .def_property_readonly("solver_status", [](const gains::IsmcGains& x) { return x.solver_status; })
      .def_property_readonly("provenance", [](const gains::IsmcGains& x) { return ProvenanceDict(x.provenance); })
      .def(
          "check_certificate", [](const gains::IsmcGains& x) { return CertificateDict(gains::CheckCertificate(x)); },
          "Re-checks the certificate with Eigen alone (gains.h: CheckCertificate)")
      .def(
          "to_json", [](const gains::IsmcGains& x) { return gains::FormatGains(x); }, "The gains file's text")
      .def("__repr__", [](const gains::IsmcGains& x) {
        return "<concord.gains.IsmcGains N=" + std::to_string(x.num_agents) + " n=" + std::to_string(x.n()) +
               " m=" + std::to_string(x.m()) + " epsilon=" + std::to_string(x.epsilon) +
               " tau_max=" + std::to_string(x.tau_max) + ">";
      });
  py::class_<gains::LqrConsensusGains>(
      g, "LqrConsensusGains", "Chapter 6: LQR consensus gains (6.3), (6.7) certified by the CARE and Lemma 6.1")
      .def_property_readonly("controller_kind",
                             [](const gains::LqrConsensusGains&) { return gains::kLqrConsensusKind; })
      .def_property_readonly("num_agents", [](const gains::LqrConsensusGains& x) { return x.num_agents; })
      .def_property_readonly("K", [](const gains::LqrConsensusGains& x) { return ToNumpy(x.K); })
      .def_property_readonly("c", [](const gains::LqrConsensusGains& x) { return x.c; })
      .def_property_readonly("P", [](const gains::LqrConsensusGains& x) { return ToNumpy(x.P); })
      .def_property_readonly("A", [](const gains::LqrConsensusGains& x) { return ToNumpy(x.A); })
      .def_property_readonly("B", [](const gains::LqrConsensusGains& x) { return ToNumpy(x.B); })
      .def_property_readonly("Q", [](const gains::LqrConsensusGains& x) { return ToNumpy(x.Q); })
      .def_property_readonly("R", [](const gains::LqrConsensusGains& x) { return ToNumpy(x.R); })
      .def_property_readonly("eigenvalues",
                             [](const gains::LqrConsensusGains& x) { return ComplexVector(x.eigenvalues); })
      .def_property_readonly("riccati_status", [](const gains::LqrConsensusGains& x) { return x.riccati_status; })
      .def_property_readonly("provenance",
                             [](const gains::LqrConsensusGains& x) { return ProvenanceDict(x.provenance); })
      .def("check_certificate",
           [](const gains::LqrConsensusGains& x) { return CertificateDict(gains::CheckCertificate(x)); })
      .def("to_json", [](const gains::LqrConsensusGains& x) { return gains::FormatGains(x); })
      .def("__repr__", [](const gains::LqrConsensusGains& x) {
        return "<concord.gains.LqrConsensusGains N=" + std::to_string(x.num_agents) + " c=" + std::to_string(x.c) + ">";
      });

  g.def("_load", &LoadGains, py::arg("path"));
  g.def(
      "_save_ismc", [](const gains::IsmcGains& x, const std::string& path) { design::WriteGainsFile(path, x); },
      py::arg("gains"), py::arg("path"));
  g.def(
      "_save_lqr", [](const gains::LqrConsensusGains& x, const std::string& path) { design::WriteGainsFile(path, x); },
      py::arg("gains"), py::arg("path"));

  py::module_ d = m.def_submodule("_design", "The designers of `concord design` (wrapped by concord.design)");
  d.def(
      "run",
      [](const std::string& source, bool is_path, const std::vector<std::string>& sets,
         const std::string& expected_kind, const std::string& gains_path, const std::string& export_sdpa) {
        const DesignOutput o = Design(source, is_path, sets, expected_kind, gains_path, export_sdpa);
        return py::make_tuple(o.exit_code, o.report, o.gains, o.controller_kind);
      },
      py::arg("source"), py::arg("is_path"), py::arg("sets"), py::arg("expected_kind"), py::arg("gains_path"),
      py::arg("export_sdpa"));
  d.def("simulate", &Simulate, py::arg("source"), py::arg("is_path"), py::arg("sets"), py::arg("gains_path"),
        py::arg("out_dir"), py::arg("catch_interrupt") = false);
}

}  // namespace concord::python
