// Chapter 5's part of the scenario skeleton (scenario.h): controller kind
// `nussbaum_mimo` on the MIMO strict-feedback agents of Section 5.4 (model
// `mimo_strict_feedback`, case1 square / case2 non-square), for
// `concord simulate` and its section of `concord reproduce`.
//
// The closed loop is integrated in continuous time: the state is
// [x_i (4), adaptive state of online::NussbaumMimoController (8)] for every
// agent i; the controllers are evaluated inside the right-hand side with
// the neighbours' messages [x_{j,1}, χ_{j,1}] of the same instant.
// Integrator (AdaptiveIntegrator, `controller.integrator`): Rosenbrock 4
// (linearly implicit, L-stable) by default, with the Jacobian by forward
// differences coloured by the graph (ClosedLoop::Jacobian: 16 evaluations of
// the right-hand side instead of 50 for four agents). Why not explicit: once
// the Nussbaum arguments have swept (ζ_{i,2} reaches 80–310 within the first
// 0.1 s of case 1), |N(ζ)| ~ 1e4–1e5 and the closed loop has real
// eigenvalues down to about −2.4e5 s⁻¹ (measured by a finite-difference
// Jacobian at t = 0.05 … 0.3 s) beside its step-1 modes near −600 ± 230i:
// Dormand–Prince is held to steps of ~1.5e-5 s by stability (70 000 steps
// per simulated second, also with the tolerance at 1e-4), fixed RK4 would
// need h < 2.8/2.4e5 ≈ 1.2e-5 s. Rosenbrock's steps are set by accuracy.
// Tolerance (absolute = relative) 1e-5 by default: on case 1's first second
// it changes tracking_rms_last_20pct by 5e-4 relative and the final ζ by
// < 1e-6 relative against 1e-7, at a quarter of the steps. First step 1e-7 s
// (the start is violent), no largest step; samples every `time.step_s` by
// dense output. The sampled inputs are sensitive: u = N(ζ_p) v_p z_p
// amplifies the integration error of z_p by |N v| ~ 1e6, so the input
// curves show noise of that size between samples (the states do not).
//
// What sets the step (issue 9, measured on case 2 with 1e-5 everywhere:
// ~31 000 steps and ~33 s of CPU per simulated second, ~15 min for 30 s;
// case 1 ~4 700 steps/s): not the filter (5.19) — its modes are −3 … −21
// s⁻¹ — nor ζ or θ̂, but x_{i,2}. The step-2 loop u = N(ζ_{i,2}) v_{i,2}
// g_{p1}ᵀ z_{i,2}/‖g_{p1}‖ slaves x_{i,2} to α_{i,1}(x_{i,1}, ζ_{i,1}, t)
// with real eigenvalues −4.5e4 … −1e5 s⁻¹ (agent 1, ζ_2 ≈ 69) and −7e6 …
// −3e7 s⁻¹ (agents 2–4, ζ_2 ≈ 2800–3600), next to step-1 modes near
// −960 ± 400i (FD Jacobian at t = 0.3 s). A linearly implicit step leaves
// x_{i,2} off that curved slow manifold by an error that grows with h
// (≈ 8e-5 at h = 3e-5 s, 1.6e-3 at 8e-4 s) whatever the stiffness, and
// case 2's leader moves 19–37 times faster than case 1's (|ẏ_r| ≤ 1.5 vs
// 0.04, 0.08); the error estimate was 99 % agent 1's x_{1,2} entries. That error decays at the
// loop's rate and reaches the outputs only through ẋ_{i,1} = x_{i,2}, so
// `x2_tolerance` (case 2: 1e-3) relaxes the tolerance of those entries
// alone (AdaptiveIntegratorOptions::error_weight): ~6 500 steps per
// simulated second and ~1.8 min of CPU for the 30 s. Against tolerance
// 1e-6 everywhere over the first second: outputs within 8e-5 (1.2e-5 at
// t > 0.8 s; 1.7e-6 with 1e-5 everywhere), tracking_rms_last_20pct 2.494e-3
// vs 2.502e-3, ζ_{i,2} within 1.2 % (the sweep of the first 0.05 s is
// sensitive), x_{i,2} samples within 3e-2 (median 2e-4: the dense output
// inside long steps), the inputs only to their noise (see above). Over the
// 30 s against x2_tolerance 1e-4 (593 000 steps, 5.7 min): outputs within
// 2e-5 after 6 s, tracking_rms_last_20pct 7.705e-3 vs 7.714e-3.
//
// Metrics (summary.json):
//  * min_constraint_margin: min over agents, output entries k and every
//    accepted integrator step and sample of min(x_{i,1k} + k_{a,k}(t),
//    k_{b,k}(t) − x_{i,1k}) (> 0 ⇔ (5.2) held);
//  * tracking_rms_last_20pct: √(mean over agents, output entries and the
//    samples with t ≥ 0.8·horizon of (y_{i,k} − y_{r,k})²) (null when the run
//    ended earlier);
//  * max_abs_input: max |u_{i,j}| over agents, entries, accepted steps and samples;
//  * finite: the run reached the horizon and every sample is finite;
//  * rbf_max_theta_hat / rbf_max_term: the network's contribution, max θ̂_{i,m}
//    and max ½ θ̂_{i,m} ‖φ_{i,m}‖² (docs/thesis_notes.md: ≈ 0 with the printed width).
//
// The known factor g_{p1} of case 2 comes from `controller.g_p1` (the
// scenario file states the factorisation chosen).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "concord/models/adaptive_integrator.h"
#include "concord/models/mimo_nonsquare_agent.h"
#include "concord/models/mimo_square_agent.h"
#include "concord/online/nussbaum_mimo_controller.h"
#include "concord/problems/input_error.h"
#include "concord/problems/scenario.h"
#include "concord/problems/scenario_controllers.h"
#include "concord/problems/svg_plot.h"

namespace concord::problems {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kStates = 4;   // x_{i,1}, x_{i,2} ∈ ℝ²
constexpr int kOutputs = 2;  // n

std::vector<models::TimeFunction> Bounds(const nlohmann::json& j) {
  const SinusoidSignal s = JsonToSignal(j);
  std::vector<models::TimeFunction> out;
  for (int k = 0; k < s.size(); ++k) {
    out.push_back(models::TimeFunction::Sine(s.amplitude[k], s.frequency_rad_s[k], s.offset[k], s.phase_rad[k]));
  }
  return out;
}

}  // namespace

bool Ch5IsCase2(const Problem& p) { return p.agents.front().parameters.at("case") == "case2"; }

online::NussbaumMimoControllerOptions Ch5ControllerOptions(const Problem& p) {
  const nlohmann::json& c = p.controller;
  online::NussbaumMimoControllerOptions o;
  o.order = 2;
  o.outputs = kOutputs;
  o.inputs = Ch5IsCase2(p) ? 3 : 2;
  o.ka = Bounds(c["k_a"]);
  o.kb = Bounds(c["k_b"]);
  o.ka_bar = JsonToVector(c["k_a_bar"]);
  o.kb_bar = JsonToVector(c["k_b_bar"]);
  if (!online::ParseNussbaumType(c["nussbaum"].get<std::string>(), &o.nussbaum.type)) {
    throw InputError("controller.nussbaum", "unknown Nussbaum function", c["nussbaum"].get<std::string>());
  }
  o.nussbaum.zeta0 = c["zeta0"].get<double>();
  o.kappa = JsonToVector(c["kappa"]);
  o.lambda = JsonToVector(c["lambda"]);
  o.mu = JsonToVector(c["mu"]);
  o.filter_rho = JsonToVector(c["filter"]["rho"]);
  o.filter_k = JsonToVector(c["filter"]["k"]);
  o.filter_beta = JsonToVector(c["filter"]["beta"]);
  const nlohmann::json& r = c["rbf"];
  o.rbf.layout = r.at("layout") == "grid" ? online::RbfCentreLayout::kGrid : online::RbfCentreLayout::kDiagonal;
  o.rbf.nodes = r["nodes"].get<int>();
  o.rbf.lo = r["lower"].get<double>();
  o.rbf.hi = r["upper"].get<double>();
  o.rbf.width = r["width"].get<double>();
  if (c.contains("g_p1") && !c["g_p1"].is_null()) o.g_p1 = JsonToMatrix(c["g_p1"]);
  return o;
}

namespace {

// The network's closed loop.
class ClosedLoop {
 public:
  explicit ClosedLoop(const Problem& p) : p_(p) {
    if (!p.leader || p.leader->signal.size() != kOutputs) {
      throw InputError("leader", "expects a leader y_r(t) with 2 entries", "");
    }
    case2_ = Ch5IsCase2(p);
    inputs_ = case2_ ? 3 : 2;
    const int n = p.num_agents();
    const online::NussbaumMimoControllerOptions o = Ch5ControllerOptions(p);
    controllers_.resize(n);
    for (int i = 0; i < n; ++i) {
      const double sign = p.agents[i].parameters.at("gain_sign").get<double>();
      signs_.push_back(sign);
      if (case2_) {
        nonsquare_.push_back(std::make_unique<models::MimoNonsquareAgent>(
            models::MimoNonsquareAgentParameters{.gain_sign = sign, .disturbance_gain = 1.0}));
      } else {
        square_.push_back(std::make_unique<models::MimoSquareAgent>(
            models::MimoSquareAgentParameters{.gain_sign = sign, .disturbance_gain = 1.0}));
      }
      std::string why;
      if (controllers_[i].Setup(o, &why) != Status::kSolved) throw InputError("controller", why, "");
    }
    adaptive_ = controllers_[0].adaptive_state_size();
    block_ = kStates + adaptive_;
    messages_.setZero(2 * kOutputs, n);
    u_.setZero(inputs_, n);
    for (int i = 0; i < n; ++i) {
      std::vector<online::NeighbourMessage> nb;
      for (int j = 0; j < n; ++j) {
        const double a = p.graph.adjacency()(i, j);
        if (a > 0.0) nb.push_back({.index = j, .weight = a, .data = messages_.col(j).data()});
      }
      neighbours_.push_back(std::move(nb));
    }
    const Eigen::VectorXd& b = p.graph.pinning();
    pinning_ = b.size() == n ? b : Eigen::VectorXd::Zero(n);
  }

  bool case2() const { return case2_; }
  int inputs() const { return inputs_; }
  int block() const { return block_; }
  int adaptive() const { return adaptive_; }
  const online::NussbaumMimoController& controller(int i) const { return controllers_[i]; }
  const Eigen::MatrixXd& inputs_now() const { return u_; }
  const std::vector<double>& signs() const { return signs_; }

  Eigen::VectorXd InitialState() const {
    const int n = p_.num_agents();
    Eigen::VectorXd s(block_ * n);
    for (int i = 0; i < n; ++i) {
      s.segment(block_ * i, kStates) = p_.agents[i].x0;
      controllers_[i].InitialAdaptiveState(s.segment(block_ * i + kStates, adaptive_));
    }
    return s;
  }

  // Evaluates every controller at (t, s). False (with `why`) when one fails.
  bool Controls(double t, const Eigen::Ref<const Eigen::VectorXd>& s, std::string* why = nullptr) {
    const int n = p_.num_agents();
    for (int i = 0; i < n; ++i) controllers_[i].ComputeMessage(t, s.data() + block_ * i, messages_.col(i));
    const Eigen::VectorXd yr = p_.leader->Evaluate(t);
    bool ok = true;
    for (int i = 0; i < n; ++i) {
      controllers_[i].SetAdaptiveState(s.segment(block_ * i + kStates, adaptive_));
      online::AgentInputs in{.time_s = t,
                             .state = s.data() + block_ * i,
                             .neighbours = neighbours_[i],
                             .leader_weight = pinning_[i],
                             .leader = pinning_[i] > 0.0 ? yr.data() : nullptr};
      if (controllers_[i].Step(in, u_.col(i)) != Status::kSolved) {
        if (ok && why != nullptr) {
          *why = std::string("agent ") + std::to_string(i + 1) + ": " + controllers_[i].last_step().reason;
        }
        ok = false;
      }
    }
    return ok;
  }

  void Rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::VectorXd> ds) {
    ++rhs_calls_;
    (void)Controls(t, s);  // a failed step gives u = 0 and frozen adaptation; the record path reports it
    const int n = p_.num_agents();
    for (int i = 0; i < n; ++i) {
      const auto x = s.segment(block_ * i, kStates);
      if (case2_) {
        nonsquare_[i]->Derivative(t, x, u_.col(i), ds.segment(block_ * i, kStates));
      } else {
        square_[i]->Derivative(t, x, u_.col(i), ds.segment(block_ * i, kStates));
      }
      ds.segment(block_ * i + kStates, adaptive_) = controllers_[i].AdaptiveStateDerivative();
    }
  }

  // ∂f/∂s and ∂f/∂t of Rhs by forward differences, using the structure:
  // agent i's derivatives depend on its own block and on the outputs x_{j,1}
  // of its in-neighbours only (through χ_{j,1}). Columns whose dependent
  // agents do not overlap are perturbed together (greedy colouring, built
  // once), so one Jacobian costs 2 + (number of colours) evaluations of Rhs
  // instead of 2 + the state size. Perturbation: fd_step·max(1, |s_c|).
  void Jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::MatrixXd> dfds,
                Eigen::Ref<Eigen::VectorXd> dfdt) {
    const Eigen::Index size = s.size();
    if (colours_.empty()) BuildColouring();
    fd_s_ = s;
    fd_f0_.resize(size);
    fd_f1_.resize(size);
    fd_h_.resize(size);
    Rhs(t, fd_s_, fd_f0_);
    dfds.setZero();
    for (const std::vector<int>& group : colours_) {
      for (int c : group) {
        fd_h_[c] = fd_step_ * std::fmax(1.0, std::fabs(s[c]));
        fd_s_[c] = s[c] + fd_h_[c];
      }
      Rhs(t, fd_s_, fd_f1_);
      for (int c : group) {
        for (int a : dependents_[c]) {
          dfds.block(block_ * a, c, block_, 1) =
              (fd_f1_.segment(block_ * a, block_) - fd_f0_.segment(block_ * a, block_)) / fd_h_[c];
        }
        fd_s_[c] = s[c];
      }
    }
    const double ht = fd_step_ * std::fmax(1.0, std::fabs(t));
    Rhs(t + ht, fd_s_, fd_f1_);
    dfdt = (fd_f1_ - fd_f0_) / ht;
    ++jacobians_;
  }
  long rhs_calls() const { return rhs_calls_; }
  int colours() {
    if (colours_.empty()) BuildColouring();
    return static_cast<int>(colours_.size());
  }

  // min over agents and entries of the distance to the bounds at (t, s).
  double MinMargin(double t, const Eigen::Ref<const Eigen::VectorXd>& s) const {
    double m = std::numeric_limits<double>::infinity();
    for (int i = 0; i < p_.num_agents(); ++i) {
      for (int k = 0; k < kOutputs; ++k) {
        const online::ConstraintBounds b = controllers_[i].Bounds(k, t);
        const double x = s[block_ * i + k];
        m = std::fmin(m, std::fmin(x + b.ka, b.kb - x));
        if (std::isnan(x)) return kNaN;
      }
    }
    return m;
  }

 private:
  const Problem& p_;
  bool case2_ = false;
  int inputs_ = 2;
  int adaptive_ = 0;
  int block_ = 0;
  std::vector<online::NussbaumMimoController> controllers_;
  std::vector<std::unique_ptr<models::MimoSquareAgent>> square_;
  std::vector<std::unique_ptr<models::MimoNonsquareAgent>> nonsquare_;
  std::vector<double> signs_;
  std::vector<std::vector<online::NeighbourMessage>> neighbours_;
  Eigen::VectorXd pinning_;
  Eigen::MatrixXd messages_, u_;
  // Jacobian structure and workspace.
  double fd_step_ = 1.4901161193847656e-08;   // √ε
  std::vector<std::vector<int>> dependents_;  // column → agents whose derivatives depend on it
  std::vector<std::vector<int>> colours_;     // groups of columns perturbed together
  Eigen::VectorXd fd_s_, fd_f0_, fd_f1_, fd_h_;
  long jacobians_ = 0;
  long rhs_calls_ = 0;

  void BuildColouring() {
    const int n = p_.num_agents();
    dependents_.assign(block_ * n, {});
    for (int a = 0; a < n; ++a) {
      for (int l = 0; l < block_; ++l) {
        std::vector<int>& d = dependents_[block_ * a + l];
        d.push_back(a);
        if (l < kOutputs) {
          for (int i = 0; i < n; ++i) {
            if (i != a && p_.graph.adjacency()(i, a) > 0.0) d.push_back(i);
          }
        }
      }
    }
    std::vector<std::vector<bool>> used;  // colour → agents already touched
    colours_.clear();
    for (int c = 0; c < block_ * n; ++c) {
      size_t k = 0;
      for (; k < colours_.size(); ++k) {
        bool free = true;
        for (int a : dependents_[c]) free = free && !used[k][a];
        if (free) break;
      }
      if (k == colours_.size()) {
        colours_.emplace_back();
        used.emplace_back(n, false);
      }
      colours_[k].push_back(c);
      for (int a : dependents_[c]) used[k][a] = true;
    }
  }
};

struct Ch5Run {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> state;   // the whole closed-loop state per sample
  std::vector<Eigen::MatrixXd> inputs;  // l × N per sample
  std::vector<Eigen::MatrixXd> gains;   // N(ζ_m) per sample, 2 × N
  std::vector<Eigen::MatrixXd> rbf;     // ½ θ̂ ‖φ‖², 2 × N
  double min_margin = std::numeric_limits<double>::infinity();
  double max_abs_u = 0.0;
  double horizon = 0.0;
  bool completed = false;
  std::string status = "not_run";
  std::string reason;
  double t_reached = 0.0;
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0;
  int jacobian_colours = 0;
  bool case2 = false;
  int block = 0, input_count = 2, agents = 0;
};

nlohmann::json Ch5Summary(const Problem& p, const Ch5Run& run, const std::vector<double>& signs) {
  nlohmann::json j;
  j["case"] = run.case2 ? "case2" : "case1";
  j["min_constraint_margin"] = FiniteOrNull(run.min_margin);
  j["max_abs_input"] = FiniteOrNull(run.max_abs_u);
  double sum = 0.0, theta_max = 0.0, rbf_max = 0.0;
  long count = 0;
  for (size_t k = 0; k < run.t.size(); ++k) {
    const Eigen::VectorXd yr = p.leader->Evaluate(run.t[k]);
    for (int i = 0; i < run.agents; ++i) {
      const int b = run.block * i;
      theta_max = std::fmax(theta_max, std::fmax(run.state[k][b + kStates + 2], run.state[k][b + kStates + 3]));
      if (run.t[k] >= 0.8 * run.horizon - 1e-9) {
        for (int e = 0; e < kOutputs; ++e) {
          sum += std::pow(run.state[k][b + e] - yr[e], 2);
          ++count;
        }
      }
    }
    rbf_max = std::fmax(rbf_max, run.rbf[k].maxCoeff());
  }
  j["tracking_rms_last_20pct"] = run.completed && count > 0 ? nlohmann::json(std::sqrt(sum / count)) : nullptr;
  j["rbf_max_theta_hat"] = theta_max;
  j["rbf_max_term"] = rbf_max;
  if (!run.t.empty()) {
    nlohmann::json zeta = nlohmann::json::array();
    for (int i = 0; i < run.agents; ++i) {
      const int b = run.block * i + kStates;
      zeta.push_back({run.state.back()[b], run.state.back()[b + 1]});
    }
    j["final_zeta"] = zeta;
  }
  j["gain_signs"] = signs;
  j["integrator"] = p.controller["integrator"];
  j["steps"] = run.steps;
  j["rhs_evaluations"] = run.rhs_evaluations;
  j["jacobian_evaluations"] = run.jacobian_evaluations;
  j["jacobian_colours"] = run.jacobian_colours;
  return j;
}

std::string Ch5Text(const nlohmann::json& j) {
  std::ostringstream o;
  o << j["scenario"].get<std::string>() << ": " << j["status"].get<std::string>()
    << " at t = " << BriefValueText(j["t_reached_s"]) << " s of " << BriefValueText(j["horizon_s"])
    << " s; min_constraint_margin " << BriefValueText(j["min_constraint_margin"]) << ", tracking_rms_last_20pct "
    << BriefValueText(j["tracking_rms_last_20pct"]) << ", max_abs_input " << BriefValueText(j["max_abs_input"])
    << ", finite " << BriefValueText(j["finite"]) << ", rbf_max_term " << BriefValueText(j["rbf_max_term"]);
  if (!j["failure"].is_null()) o << "\n  " << j["failure"]["reason"].get<std::string>();
  return o.str();
}

// The figures draw fewer points than the CSVs hold (30 000 samples per
// series over 30 s made each SVG ~2–4 MB): the time axis is cut into
// `columns` equal bins (one per pixel of the picture's width) and each
// bin keeps, in time order, its first, lowest, highest and last sample, so
// every extreme and the line's path between bins survive. A non-finite
// sample is kept as it is (it splits the polyline). Marker series and
// series with ≤ 4 points per bin are returned unchanged.
PlotSeries Thinned(PlotSeries s, int columns) {
  const size_t n = s.x.size();
  if (s.markers || columns < 1 || n <= 4 * static_cast<size_t>(columns) || s.y.size() != n) return s;
  const double x0 = s.x.front(), span = s.x.back() - s.x.front();
  if (!(span > 0.0) || !std::isfinite(span)) return s;
  auto bin = [&](size_t k) {
    return std::min(columns - 1, static_cast<int>(std::floor((s.x[k] - x0) / span * columns)));
  };
  std::vector<double> x, y;
  x.reserve(4 * static_cast<size_t>(columns) + 16);
  y.reserve(x.capacity());
  size_t k = 0;
  while (k < n) {
    if (!std::isfinite(s.y[k]) || !std::isfinite(s.x[k])) {
      x.push_back(s.x[k]);
      y.push_back(s.y[k]);
      ++k;
      continue;
    }
    const int b = bin(k);
    size_t lo = k, hi = k, last = k, j = k + 1;
    for (; j < n && std::isfinite(s.y[j]) && std::isfinite(s.x[j]) && bin(j) == b; ++j) {
      if (s.y[j] < s.y[lo]) lo = j;
      if (s.y[j] > s.y[hi]) hi = j;
      last = j;
    }
    size_t keep[4] = {k, std::min(lo, hi), std::max(lo, hi), last};
    for (int q = 0; q < 4; ++q) {
      if (q > 0 && keep[q] == keep[q - 1]) continue;
      x.push_back(s.x[keep[q]]);
      y.push_back(s.y[keep[q]]);
    }
    k = j;
  }
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

void Ch5WriteResults(Recorder& w, const Problem& p, const Ch5Run& run) {
  const int n = run.agents;
  const int every = p.output.at("csv_every").get<int>();
  TimeSeriesTable states, inputs, adaptive;
  states.columns = {"t_s", "y_r_1", "y_r_2", "k_a_1", "k_a_2", "k_b_1", "k_b_2"};
  inputs.columns = {"t_s"};
  adaptive.columns = {"t_s"};
  for (int i = 0; i < n; ++i) {
    const std::string a = std::to_string(i + 1);
    for (const char* s : {"x11_", "x12_", "x21_", "x22_"}) states.columns.push_back(std::string(s) + a);
    for (int l = 0; l < run.input_count; ++l)
      inputs.columns.push_back(std::string("u") + std::to_string(l + 1) + "_" + a);
    for (const char* s : {"zeta1_", "zeta2_", "N1_", "N2_", "theta_hat1_", "theta_hat2_", "rbf_term1_", "rbf_term2_"})
      adaptive.columns.push_back(std::string(s) + a);
  }
  const std::vector<models::TimeFunction> ka = Bounds(p.controller["k_a"]), kb = Bounds(p.controller["k_b"]);
  for (size_t k = 0; k < run.t.size(); ++k) {
    const double t = run.t[k];
    const Eigen::VectorXd yr = p.leader->Evaluate(t);
    std::vector<double> rs{t, yr[0], yr[1], ka[0](t), ka[1](t), kb[0](t), kb[1](t)}, ri{t}, ra{t};
    for (int i = 0; i < n; ++i) {
      const int b = run.block * i;
      for (int e = 0; e < kStates; ++e) rs.push_back(run.state[k][b + e]);
      for (int l = 0; l < run.input_count; ++l) ri.push_back(run.inputs[k](l, i));
      ra.push_back(run.state[k][b + kStates]);
      ra.push_back(run.state[k][b + kStates + 1]);
      ra.push_back(run.gains[k](0, i));
      ra.push_back(run.gains[k](1, i));
      ra.push_back(run.state[k][b + kStates + 2]);
      ra.push_back(run.state[k][b + kStates + 3]);
      ra.push_back(run.rbf[k](0, i));
      ra.push_back(run.rbf[k](1, i));
    }
    states.AddRow(std::move(rs));
    inputs.AddRow(std::move(ri));
    adaptive.AddRow(std::move(ra));
  }
  w.Csv("states", states, every);
  w.Csv("inputs", inputs, every);
  w.Csv("adaptive", adaptive, every);
  const bool figures = !p.output.contains("figures") || p.output["figures"].get<bool>();
  if (!figures) return;
  const int f0 = run.case2 ? 10 : 5;  // Figs. 5.5–5.9 (case 1), 5.10–5.13 (case 2)
  auto plot = [&](const std::string& name, const std::vector<PlotSeries>& series, const std::string& title,
                  const std::string& ylabel) {
    PlotOptions o;
    o.title = title;
    o.y_label = ylabel;
    std::vector<PlotSeries> thin;
    for (const PlotSeries& s : series) thin.push_back(Thinned(s, o.width_px));
    w.Figure(name, thin, o, title);
  };
  auto column = [&](const TimeSeriesTable& tab, const std::string& name) {
    return PlotSeries{name, tab.Column("t_s"), tab.Column(name), false};
  };
  for (int e = 0; e < kOutputs; ++e) {
    const std::string ee = std::to_string(e + 1);
    std::vector<PlotSeries> s;
    for (int i = 0; i < n; ++i) s.push_back(column(states, "x1" + ee + std::string("_") + std::to_string(i + 1)));
    s.push_back(column(states, "y_r_" + ee));
    PlotSeries lo = column(states, "k_a_" + ee);
    for (double& v : lo.y) v = -v;
    lo.label = "−k_a_" + ee;
    s.push_back(lo);
    s.push_back(column(states, "k_b_" + ee));
    const std::string fig = std::string("5.") + std::to_string(f0 + e);
    plot(std::string("fig5_") + std::to_string(f0 + e) + "_x1" + ee, s,
         "Fig. " + fig + ": outputs x_{i,1" + ee + "}, leader y_r" + ee + " and the bounds (5.32)",
         "x_{i,1" + ee + "}");
  }
  std::vector<PlotSeries> x2;
  for (int i = 0; i < n; ++i) {
    for (const char* s : {"x21_", "x22_"}) x2.push_back(column(states, std::string(s) + std::to_string(i + 1)));
  }
  plot(std::string("fig5_") + std::to_string(f0 + 2) + "_x2", x2,
       std::string("Fig. 5.") + std::to_string(f0 + 2) + ": states x_{i,2}", "x_{i,2}");
  std::vector<PlotSeries> u;
  for (size_t c = 1; c < inputs.columns.size(); ++c) u.push_back(column(inputs, inputs.columns[c]));
  plot(std::string("fig5_") + std::to_string(f0 + 3) + "_inputs", u,
       std::string("Fig. 5.") + std::to_string(f0 + 3) + ": control inputs u_i", "u");
  std::vector<PlotSeries> z, g;
  for (int i = 0; i < n; ++i) {
    const std::string a = std::to_string(i + 1);
    z.push_back(column(adaptive, "zeta2_" + a));
    g.push_back(column(adaptive, "N2_" + a));
  }
  const std::string f9 = run.case2 ? "(as Fig. 5.9)" : "Fig. 5.9";
  plot("fig5_9_zeta" + std::string(run.case2 ? "_case2" : ""), z, f9 + ": Nussbaum arguments ζ_{i,p}", "ζ_{i,2}");
  plot("fig5_9_gain" + std::string(run.case2 ? "_case2" : ""), g, f9 + ": Nussbaum gains N(ζ_{i,p})", "N(ζ_{i,2})");
}

// Case 1 with agent `agent`'s control gain sign flipped (the controller is
// not told): the unknown-direction variant reported beside the nominal run.
Problem Flipped(const Problem& p, int agent) {
  Problem q = p;
  q.name = p.name + "_flipped";
  q.agents[agent].parameters["gain_sign"] = -q.agents[agent].parameters.at("gain_sign").get<double>();
  return q;
}

class Ch5Scenario final : public ContinuousScenario {
 public:
  void Configure(const ScenarioInputs& in) override {
    p_ = in.problem;
    loop_ = std::make_unique<ClosedLoop>(*p_);
    run_.case2 = loop_->case2();
    run_.block = loop_->block();
    run_.input_count = loop_->inputs();
    run_.agents = p_->num_agents();
    run_.horizon = p_->time.horizon_s;
  }

  Eigen::VectorXd InitialState() override { return loop_->InitialState(); }

  models::ClosedLoopIntegrationOptions IntegrationOptions() const override {
    const Problem& p = *p_;
    const ClosedLoop& loop = *loop_;
    const double dt = p.time.step_s;
    const nlohmann::json& ij = p.controller["integrator"];
    models::ClosedLoopIntegrationOptions o;
    models::AdaptiveIntegratorOptions& io = o.integrator;
    io.method = ij["method"].get<std::string>() == "dormand_prince5" ? models::AdaptiveMethod::kDormandPrince5
                                                                     : models::AdaptiveMethod::kRosenbrock4;
    io.absolute_tolerance = ij["tolerance"].get<double>();
    io.relative_tolerance = io.absolute_tolerance;
    io.initial_step_s = std::fmin(ij["initial_step_s"].get<double>(), dt);
    io.max_step_s = ij["max_step_s"].get<double>();
    // x_{i,2}'s own tolerance (`x2_tolerance`, default `tolerance`): the error
    // scale of those entries is multiplied by x2_tolerance / tolerance.
    if (ij.contains("x2_tolerance") && !ij["x2_tolerance"].is_null() &&
        io.method == models::AdaptiveMethod::kRosenbrock4) {
      const double w = ij["x2_tolerance"].get<double>() / io.absolute_tolerance;
      io.error_weight = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(loop.block()) * p.num_agents());
      for (int i = 0; i < p.num_agents(); ++i)
        io.error_weight.segment(loop.block() * i + kOutputs, kOutputs).setConstant(w);
    }
    o.horizon_s = p.time.horizon_s;
    o.sample_period_s = dt;
    o.samples = p.time.steps;
    return o;
  }

  void Rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) override {
    loop_->Rhs(t, x, dx);
  }
  bool HasJacobian() const override { return true; }
  void Jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> dfdx,
                Eigen::Ref<Eigen::VectorXd> dfdt) override {
    loop_->Jacobian(t, x, dfdx, dfdt);
  }

  // Every accepted step: the margin and the input there too (the violent
  // start lies between the first samples).
  std::optional<models::RunFailure> AfterStep(double t, const Eigen::Ref<const Eigen::VectorXd>& x) override {
    std::string why;
    if (!loop_->Controls(t, x, &why)) {
      run_.min_margin = std::fmin(run_.min_margin, loop_->MinMargin(t, x));
      return models::RunFailure{models::RunStatus::kControllerFailed, t, -1,
                                why + std::string(" at t = ") + std::to_string(t) + " s"};
    }
    run_.min_margin = std::fmin(run_.min_margin, loop_->MinMargin(t, x));
    run_.max_abs_u = std::fmax(run_.max_abs_u, loop_->inputs_now().cwiseAbs().maxCoeff());
    return std::nullopt;
  }

  // One sample; a failure when the controls cannot be evaluated there.
  std::optional<models::RunFailure> Sample(double t, const Eigen::Ref<const Eigen::VectorXd>& s) override {
    ClosedLoop& loop = *loop_;
    Ch5Run& run = run_;
    std::string why;
    if (!loop.Controls(t, s, &why)) return models::RunFailure{models::RunStatus::kControllerFailed, t, -1, why};
    run.min_margin = std::fmin(run.min_margin, loop.MinMargin(t, s));
    run.max_abs_u = std::fmax(run.max_abs_u, loop.inputs_now().cwiseAbs().maxCoeff());
    run.t.push_back(t);
    run.state.push_back(s);
    run.inputs.push_back(loop.inputs_now());
    Eigen::MatrixXd g(2, run.agents), r(2, run.agents);
    for (int i = 0; i < run.agents; ++i) {
      const online::NussbaumMimoController& c = loop.controller(i);
      g.col(i) = c.gains();
      for (int m = 0; m < 2; ++m) r(m, i) = 0.5 * c.adaptive_state()[c.theta_index(m)] * c.phi_squared_norms()[m];
    }
    run.gains.push_back(g);
    run.rbf.push_back(r);
    return std::nullopt;
  }

  models::RunFailure ClassifyStop(double t, const Eigen::VectorXd&, const models::AdaptiveIntegrator& integ) override {
    return {models::RunStatus::kIntegrationFailed, t, -1,
            std::string(models::IntegrationStopName(integ.last_stop())) + " at t = " + std::to_string(t) + " s"};
  }

  bool SignalsFinite() const override {
    for (size_t k = 0; k < run_.t.size(); ++k)
      if (!run_.state[k].allFinite() || !run_.inputs[k].allFinite()) return false;
    return true;
  }

  nlohmann::json Metrics(const RunRecord& rr) const override {
    Ch5Run run = run_;
    run.completed = rr.completed;
    run.steps = rr.integration.steps;
    run.rhs_evaluations = loop_->rhs_calls();  // the integrator's and the Jacobian's
    run.jacobian_colours = loop_->colours();
    run.jacobian_evaluations = rr.integration.jacobian_evaluations;
    std::vector<double> signs;
    for (const AgentSpec& a : p_->agents) signs.push_back(a.parameters.at("gain_sign").get<double>());
    return Ch5Summary(*p_, run, signs);
  }

  void Write(Recorder& w, const RunRecord&) const override { Ch5WriteResults(w, *p_, run_); }

 private:
  const Problem* p_ = nullptr;
  std::unique_ptr<ClosedLoop> loop_;
  Ch5Run run_;
};

const bool kRegistered = RegisterScenario([] {
  ScenarioKind k;
  k.controller_kind = "nussbaum_mimo";
  k.report_title = "unknown control directions, time-varying asymmetric constraints";
  k.make = [] { return std::make_unique<Ch5Scenario>(); };
  k.text = Ch5Text;
  k.definite = [](const nlohmann::json& s) { return s.at("completed").get<bool>() && s.at("finite").get<bool>(); };
  k.report_metrics = {"status", "min_constraint_margin", "tracking_rms_last_20pct", "max_abs_input",
                      "finite", "rbf_max_term"};
  k.report_key_numbers = {
      {"how the run ended", "", "simulation.status", false},
      {"smallest constraint margin", "(5.32)", "simulation.min_constraint_margin", true},
      {"tracking RMS, last 20 %", "", "simulation.tracking_rms_last_20pct", true},
      {"largest |u|", "", "simulation.max_abs_input", false},
      {"control directions (gain signs)", "", "simulation.gain_signs", false},
      {"final Nussbaum arguments ζ", "(5.13)", "simulation.final_zeta", false},
      {"largest RBF term", "", "simulation.rbf_max_term", false},
  };
  // Case 1 as given is nominal: the report runs the flipped-sign variant (agent 1) beside it.
  k.variants = [](const Problem& p) {
    bool any_flipped = false;
    for (const AgentSpec& a : p.agents) any_flipped = any_flipped || a.parameters.at("gain_sign").get<double>() < 0.0;
    std::vector<ScenarioVariant> v;
    if (p.agents.front().parameters.at("case") == "case1" && !any_flipped)
      v.push_back({"agent1_sign_flipped", "agent1_sign_flipped", [](const Problem& q) { return Flipped(q, 0); }});
    return v;
  };
  k.nominal_caption = "nominal";
  return k;
}());

}  // namespace
}  // namespace concord::problems
