// concord.online's adaptive networks of Chapters 3–5, stepped on numpy
// arrays (one column per agent) and set up from a scenario file (path or
// dict) by the readers `concord simulate` uses
// (problems/scenario_controllers.h):
//
//  * AdaptiveBacksteppingNetwork: Chapter 3's event-triggered adaptive
//    backstepping (3.6)–(3.39) (online/adaptive_backstepping_controller.h);
//  * RbfnnFaultTolerantNetwork: Chapter 4's RBF-NN fault-tolerant law
//    (4.6)–(4.33) (online/rbfnn_fault_tolerant_controller.h);
//  * NussbaumMimoNetwork: Chapter 5's Nussbaum MIMO law (5.6)–(5.28)
//    (online/nussbaum_mimo_controller.h).
//
// Each has evaluate(...) (the continuous-time use: the law and the
// derivatives of its adaptive states at given states, nothing kept) and
// step(...) (the sampled-data use: the adaptive states advance by forward
// Euler from the previous call, s ← s + Δt·ṡ, and are kept). Agent i hears
// its in-neighbours' current messages (a_ij > 0 of the scenario's graph) and
// the leader when b_i > 0. A controller that cannot compute its input (an
// output outside its constraint, nobody heard, a non-finite number) gives
// its safe input and zero derivatives; its status word is in last["status"].
// Setup checks and allocates; the steps release the GIL and do not allocate
// inside the controllers.

#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "concord/online/adaptive_backstepping_controller.h"
#include "concord/online/message_board.h"
#include "concord/online/nussbaum_mimo_controller.h"
#include "concord/online/rbfnn_fault_tolerant_controller.h"
#include "concord/problems/problem.h"
#include "concord/problems/scenario_controllers.h"
#include "numpy_args.h"

namespace concord::python {
namespace {

double TimeArg(double t) {
  if (!std::isfinite(t)) throw ArgValueError("time_s must be finite, got " + std::to_string(t));
  return t;
}

problems::Problem LoadKind(const std::string& source, bool is_path, const std::vector<std::string>& sets,
                           const char* kind, const char* cls) {
  problems::Problem p;
  {
    py::gil_scoped_release release;
    p = LoadProblem(source, is_path, sets);
  }
  if (p.controller_kind != kind)
    throw ArgValueError(std::string("problem: controller.kind must be '") + kind + "' for " + cls + ", got '" +
                        p.controller_kind + "'");
  return p;
}

// b_i of every agent (zero when the graph pins nobody).
Eigen::VectorXd Pinning(const models::Graph& g, int n) {
  return g.pinning().size() == n ? g.pinning() : Eigen::VectorXd::Zero(n);
}

// Adaptive states s (rows × N), moved by forward Euler between step() calls.
class EulerBetweenCalls {
 public:
  void Reset(const Eigen::MatrixXd& s0) {
    s_ = s0;
    s_dot_ = Eigen::MatrixXd::Zero(s0.rows(), s0.cols());
    started_ = false;
  }
  void Set(const Eigen::MatrixXd& s) {  // the next step evaluates at s as given
    s_ = s;
    s_dot_.setZero();
  }
  // s at time t; ValueError when t is before the previous call.
  const Eigen::MatrixXd& Advance(double t) {
    if (started_) {
      const double dt = t - t_;
      if (dt < 0.0)
        throw ArgValueError("time_s must not go back: the previous step was at " + std::to_string(t_) + ", got " +
                            std::to_string(t));
      s_ += dt * s_dot_;
    }
    t_ = t;
    started_ = true;
    return s_;
  }
  Eigen::MatrixXd& derivative() { return s_dot_; }
  const Eigen::MatrixXd& state() const { return s_; }

 private:
  Eigen::MatrixXd s_, s_dot_;
  double t_ = 0.0;
  bool started_ = false;
};

py::list Columns(const std::vector<Eigen::VectorXd>& v) {
  py::list l;
  for (const auto& c : v) l.append(ToNumpyVector(c));
  return l;
}

py::list Words(const std::vector<Status>& s) {
  py::list l;
  for (Status x : s) l.append(StatusWord(x));
  return l;
}

// ---- Chapter 3 --------------------------------------------------------------

class BacksteppingNetwork {
 public:
  BacksteppingNetwork(const std::string& source, bool is_path, const std::vector<std::string>& sets)
      : p_(LoadKind(source, is_path, sets, "adaptive_backstepping_event_triggered", "AdaptiveBacksteppingNetwork")),
        n_(p_.num_agents()) {
    const std::vector<online::BacksteppingAgentSetup> agents = problems::Ch3AgentSetups(p_);
    order_ = agents.front().controller.order;
    board_ = std::make_unique<online::MessageBoard>(p_.graph, order_);  // each agent transmits x_i
    ctl_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      std::vector<online::AdaptiveBacksteppingController::Neighbour> nbs;
      for (const auto& m : board_->neighbours(i)) nbs.push_back({m.index, agents[m.index].regressor});
      if (ctl_[i].Setup(agents[i].controller, agents[i].regressor, nbs) != Status::kSolved)
        throw ArgValueError("agent " + std::to_string(i) + ": " + ctl_[i].setup_message());
      sizes_.push_back(ctl_[i].controller_state_size());
    }
    c_.resize(n_);
    c_dot_.resize(n_);
    for (int i = 0; i < n_; ++i) c_[i] = c_dot_[i] = Eigen::VectorXd::Zero(sizes_[i]);
    eval_.resize(n_);
    status_.assign(n_, Status::kInvalidInput);
    fired_.assign(n_, 0);
    w_ = Eigen::VectorXd::Zero(n_);
    u1_ = Eigen::VectorXd::Zero(1);
  }

  int num_agents() const { return n_; }
  int order() const { return order_; }
  py::array_t<double> adjacency() const { return ToNumpy(p_.graph.adjacency()); }
  std::vector<int> sizes() const { return sizes_; }

  py::list InitialState(py::handle x_obj) {
    const Eigen::MatrixXd x = MatrixArg(x_obj, "x", order_, n_).ref();
    std::vector<Eigen::VectorXd> c(n_);
    for (int i = 0; i < n_; ++i) {
      c[i].resize(sizes_[i]);
      ctl_[i].InitialControllerState(x.col(i).data(), c[i]);
    }
    return Columns(c);
  }

  py::tuple Evaluate(double t, py::handle x_obj, py::handle c_obj) {
    TimeArg(t);
    x_ = MatrixArg(x_obj, "x", order_, n_).ref();
    ReadStates(c_obj, "c", c_);
    Eigen::VectorXd v(n_);
    {
      py::gil_scoped_release release;
      Post();
      for (int i = 0; i < n_; ++i) {
        status_[i] = ctl_[i].Evaluate(Inputs(i, t), c_[i], c_dot_[i], &eval_[i]);
        if (status_[i] != Status::kSolved) {
          eval_[i] = online::AdaptiveBacksteppingEvaluation{};
          c_dot_[i].setZero();
        }
        v[i] = eval_[i].v;
      }
    }
    return py::make_tuple(ToNumpyVector(v), Columns(c_dot_));
  }

  py::array_t<double> Step(double t, py::handle x_obj) {
    TimeArg(t);
    x_ = MatrixArg(x_obj, "x", order_, n_).ref();
    {
      py::gil_scoped_release release;
      Post();
      for (int i = 0; i < n_; ++i) {
        const long before = ctl_[i].trigger().events();
        status_[i] = ctl_[i].Step(Inputs(i, t), u1_);  // Euler on c, (3.38), trigger (3.29)
        w_[i] = u1_[0];
        fired_[i] = ctl_[i].trigger().events() > before;
        eval_[i] = status_[i] == Status::kSolved ? ctl_[i].last_evaluation() : online::AdaptiveBacksteppingEvaluation{};
      }
    }
    return ToNumpyVector(w_);
  }

  py::list State() const {
    std::vector<Eigen::VectorXd> c(n_);
    for (int i = 0; i < n_; ++i) c[i] = ctl_[i].controller_state();
    return Columns(c);
  }
  void SetState(py::handle c_obj) {
    std::vector<Eigen::VectorXd> c(n_);
    ReadStates(c_obj, "controller_state", c);
    for (int i = 0; i < n_; ++i) ctl_[i].set_controller_state(c[i]);
  }
  std::vector<long> Events() const {
    std::vector<long> e;
    for (const auto& c : ctl_) e.push_back(c.trigger().events());
    return e;
  }
  std::vector<bool> Fired() const { return std::vector<bool>(fired_.begin(), fired_.end()); }
  void Reset() {
    for (auto& c : ctl_) c.Reset();
    fired_.assign(n_, 0);
  }

  py::dict Last() const {
    Eigen::VectorXd v(n_), an(n_), ab(n_), eta(n_);
    Eigen::MatrixXd e(order_, n_);
    for (int i = 0; i < n_; ++i) {
      v[i] = eval_[i].v, an[i] = eval_[i].alpha_n, ab[i] = eval_[i].alpha_bar, eta[i] = eval_[i].eta;
      for (int q = 0; q < order_; ++q) e(q, i) = eval_[i].e[q];
    }
    py::dict d;
    d["status"] = Words(status_);
    d["v"] = ToNumpyVector(v);
    d["alpha_n"] = ToNumpyVector(an);
    d["alpha_bar"] = ToNumpyVector(ab);
    d["eta"] = ToNumpyVector(eta);
    d["e"] = ToNumpy(e);
    return d;
  }

 private:
  void Post() {
    for (int i = 0; i < n_; ++i) board_->message(i) = x_.col(i);
  }
  online::AgentInputs Inputs(int i, double t) const {
    return {.time_s = t, .state = x_.col(i).data(), .neighbours = board_->neighbours(i)};
  }
  void ReadStates(py::handle obj, const char* name, std::vector<Eigen::VectorXd>& out) const {
    if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj))
      throw ArgTypeError(std::string(name) + " must be a sequence of N = " + std::to_string(n_) +
                         " arrays (one per agent)");
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
    if (static_cast<int>(seq.size()) != n_)
      throw ArgValueError(std::string(name) + " must hold N = " + std::to_string(n_) + " arrays, got " +
                          std::to_string(seq.size()));
    for (int i = 0; i < n_; ++i)
      out[i] = VectorArg(seq[i], std::string(name) + "[" + std::to_string(i) + "]", sizes_[i]);
  }

  problems::Problem p_;
  int n_ = 0, order_ = 0;
  std::unique_ptr<online::MessageBoard> board_;
  std::vector<online::AdaptiveBacksteppingController> ctl_;
  std::vector<int> sizes_;
  std::vector<Eigen::VectorXd> c_, c_dot_;
  std::vector<online::AdaptiveBacksteppingEvaluation> eval_;
  std::vector<Status> status_;
  std::vector<unsigned char> fired_;
  Eigen::MatrixXd x_;
  Eigen::VectorXd w_, u1_;
};

// ---- Chapter 4 --------------------------------------------------------------

class RbfnnNetwork {
 public:
  RbfnnNetwork(const std::string& source, bool is_path, const std::vector<std::string>& sets)
      : p_(LoadKind(source, is_path, sets, "rbfnn_fault_tolerant", "RbfnnFaultTolerantNetwork")),
        n_(p_.num_agents()),
        board_(p_.graph, online::RbfnnFaultTolerantController::kMessageSize),
        pinning_(Pinning(p_.graph, n_)) {
    const online::RbfnnFaultTolerantControllerOptions o = problems::Ch4ControllerOptions(p_);
    order_ = o.order;
    ctl_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      std::string why;
      if (ctl_[i].Setup(o, &why) != Status::kSolved) throw ArgValueError("controller: " + why);
    }
    omega_ = Eigen::VectorXd::Zero(n_);
    u1_ = Eigen::VectorXd::Zero(1);
    status_.assign(n_, Status::kInvalidInput);
    euler_.Reset(Initial());
  }

  int num_agents() const { return n_; }
  int order() const { return order_; }
  py::array_t<double> adjacency() const { return ToNumpy(p_.graph.adjacency()); }
  py::array_t<double> pinning() const { return ToNumpyVector(pinning_); }
  py::array_t<double> InitialEstimates() const { return ToNumpy(Initial()); }

  py::array_t<double> Messages(py::handle x_obj) {
    const Eigen::MatrixXd x = MatrixArg(x_obj, "x", order_, n_).ref();
    Eigen::MatrixXd m(online::RbfnnFaultTolerantController::kMessageSize, n_);
    for (int i = 0; i < n_; ++i) ctl_[i].ComputeMessage(x.col(i).data(), m.col(i));
    return ToNumpy(m);
  }

  py::tuple Evaluate(double t, py::handle x_obj, double y_r, py::handle est_obj) {
    TimeArg(t);
    const Eigen::MatrixXd x = MatrixArg(x_obj, "x", order_, n_).ref();
    CheckLeader(y_r);
    const Eigen::MatrixXd est = MatrixArg(est_obj, "estimates", 2, n_).ref();
    Eigen::MatrixXd d(2, n_);
    {
      py::gil_scoped_release release;
      Run(t, x, y_r, est, d);
    }
    return py::make_tuple(ToNumpyVector(omega_), ToNumpy(d));
  }

  py::array_t<double> Step(double t, py::handle x_obj, double y_r) {
    TimeArg(t);
    const Eigen::MatrixXd x = MatrixArg(x_obj, "x", order_, n_).ref();
    CheckLeader(y_r);
    const Eigen::MatrixXd& est = euler_.Advance(t);
    {
      py::gil_scoped_release release;
      Run(t, x, y_r, est, euler_.derivative());
    }
    return ToNumpyVector(omega_);
  }

  py::array_t<double> Estimates() const { return ToNumpy(euler_.state()); }
  void SetEstimates(py::handle obj) { euler_.Set(MatrixArg(obj, "estimates", 2, n_).ref()); }
  py::array_t<double> Derivatives() { return ToNumpy(euler_.derivative()); }
  void Reset() { euler_.Reset(Initial()); }

  py::dict Last() const {
    Eigen::MatrixXd z(order_, n_), alpha(order_ - 1, n_), phi2(order_, n_);
    Eigen::VectorXd v(n_), om(n_), chi(n_), psi(n_), gr(n_), margin(n_);
    py::list reasons;
    for (int i = 0; i < n_; ++i) {
      const online::RbfnnStepDiagnostics& s = ctl_[i].last_step();
      z.col(i) = ctl_[i].z(), alpha.col(i) = ctl_[i].alpha(), phi2.col(i) = ctl_[i].phi_squared_norms();
      v[i] = s.v, om[i] = s.omega, chi[i] = s.chi, psi[i] = s.psi, gr[i] = s.gamma_r, margin[i] = s.margin;
      reasons.append(s.reason);
    }
    py::dict d;
    d["status"] = Words(status_);
    d["reason"] = reasons;
    d["z"] = ToNumpy(z);
    d["alpha"] = ToNumpy(alpha);
    d["phi_squared_norms"] = ToNumpy(phi2);
    d["v"] = ToNumpyVector(v);
    d["omega"] = ToNumpyVector(om);
    d["chi"] = ToNumpyVector(chi);
    d["psi"] = ToNumpyVector(psi);
    d["gamma_r"] = ToNumpyVector(gr);
    d["margin"] = ToNumpyVector(margin);
    return d;
  }

 private:
  Eigen::MatrixXd Initial() const {
    Eigen::MatrixXd e(2, n_);
    for (int i = 0; i < n_; ++i) e.col(i) << ctl_[i].options().theta_hat0, ctl_[i].options().vartheta_hat0;
    return e;
  }
  static void CheckLeader(double y_r) {
    if (!std::isfinite(y_r)) throw ArgValueError("y_r must be finite, got " + std::to_string(y_r));
  }
  // Messages first (4.6 needs the neighbours' χ, ψ), then every agent's law.
  void Run(double t, const Eigen::MatrixXd& x, double y_r, const Eigen::MatrixXd& est, Eigen::Ref<Eigen::MatrixXd> d) {
    for (int i = 0; i < n_; ++i) ctl_[i].ComputeMessage(x.col(i).data(), board_.message(i));
    for (int i = 0; i < n_; ++i) {
      ctl_[i].SetEstimates(est(0, i), est(1, i));
      const online::AgentInputs in{.time_s = t,
                                   .state = x.col(i).data(),
                                   .neighbours = board_.neighbours(i),
                                   .leader_weight = pinning_[i],
                                   .leader = &y_r};
      status_[i] = ctl_[i].Step(in, u1_);
      omega_[i] = u1_[0];
      ctl_[i].EstimateDerivatives(&d(0, i), &d(1, i));
    }
  }

  problems::Problem p_;
  int n_ = 0, order_ = 0;
  online::MessageBoard board_;
  Eigen::VectorXd pinning_;
  std::vector<online::RbfnnFaultTolerantController> ctl_;
  Eigen::VectorXd omega_, u1_;
  std::vector<Status> status_;
  EulerBetweenCalls euler_;
};

// ---- Chapter 5 --------------------------------------------------------------

class NussbaumNetwork {
 public:
  NussbaumNetwork(const std::string& source, bool is_path, const std::vector<std::string>& sets)
      : p_(LoadKind(source, is_path, sets, "nussbaum_mimo", "NussbaumMimoNetwork")),
        n_(p_.num_agents()),
        pinning_(Pinning(p_.graph, n_)) {
    const online::NussbaumMimoControllerOptions o = problems::Ch5ControllerOptions(p_);
    order_ = o.order, outputs_ = o.outputs, inputs_ = o.inputs;
    ctl_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      std::string why;
      if (ctl_[i].Setup(o, &why) != Status::kSolved) throw ArgValueError("controller: " + why);
    }
    size_ = ctl_[0].adaptive_state_size();
    board_ = std::make_unique<online::MessageBoard>(p_.graph, 2 * outputs_);
    u_ = Eigen::MatrixXd::Zero(inputs_, n_);
    ui_ = Eigen::VectorXd::Zero(inputs_);
    status_.assign(n_, Status::kInvalidInput);
    euler_.Reset(Initial());
  }

  int num_agents() const { return n_; }
  int order() const { return order_; }
  int outputs() const { return outputs_; }
  int inputs() const { return inputs_; }
  int size() const { return size_; }
  py::array_t<double> adjacency() const { return ToNumpy(p_.graph.adjacency()); }
  py::array_t<double> pinning() const { return ToNumpyVector(pinning_); }
  py::array_t<double> InitialState() const { return ToNumpy(Initial()); }

  py::array_t<double> Messages(double t, py::handle x_obj) {
    TimeArg(t);
    const Eigen::MatrixXd x = MatrixArg(x_obj, "x", order_ * outputs_, n_).ref();
    Eigen::MatrixXd m(2 * outputs_, n_);
    for (int i = 0; i < n_; ++i) ctl_[i].ComputeMessage(t, x.col(i).data(), m.col(i));
    return ToNumpy(m);
  }

  py::tuple Evaluate(double t, py::handle x_obj, py::handle yr_obj, py::handle a_obj) {
    TimeArg(t);
    const Eigen::MatrixXd x = MatrixArg(x_obj, "x", order_ * outputs_, n_).ref();
    const Eigen::VectorXd yr = VectorArg(yr_obj, "y_r", outputs_);
    const Eigen::MatrixXd a = MatrixArg(a_obj, "adaptive", size_, n_).ref();
    Eigen::MatrixXd d(size_, n_);
    {
      py::gil_scoped_release release;
      Run(t, x, yr, a, d);
    }
    return py::make_tuple(ToNumpy(u_), ToNumpy(d));
  }

  py::array_t<double> Step(double t, py::handle x_obj, py::handle yr_obj) {
    TimeArg(t);
    const Eigen::MatrixXd x = MatrixArg(x_obj, "x", order_ * outputs_, n_).ref();
    const Eigen::VectorXd yr = VectorArg(yr_obj, "y_r", outputs_);
    const Eigen::MatrixXd& a = euler_.Advance(t);
    {
      py::gil_scoped_release release;
      Run(t, x, yr, a, euler_.derivative());
    }
    return ToNumpy(u_);
  }

  py::array_t<double> State() const { return ToNumpy(euler_.state()); }
  void SetState(py::handle obj) { euler_.Set(MatrixArg(obj, "adaptive_state", size_, n_).ref()); }
  py::array_t<double> Derivative() { return ToNumpy(euler_.derivative()); }
  void Reset() { euler_.Reset(Initial()); }

  py::dict Last() const {
    py::list z, alpha, reasons;
    Eigen::MatrixXd v(order_, n_), gains(order_, n_), phi2(order_, n_), chi(outputs_, n_), psi(outputs_, n_),
        omega(outputs_, n_), eta(outputs_, n_);
    Eigen::VectorXd margin(n_), h(n_);
    for (int i = 0; i < n_; ++i) {
      const online::NussbaumMimoController& c = ctl_[i];
      z.append(ToNumpy(c.z()));
      alpha.append(ToNumpy(c.alpha()));
      v.col(i) = c.v(), gains.col(i) = c.gains(), phi2.col(i) = c.phi_squared_norms();
      chi.col(i) = c.chi(), psi.col(i) = c.psi(), omega.col(i) = c.omega(), eta.col(i) = c.eta_r();
      margin[i] = c.last_step().min_margin, h[i] = c.last_step().h;
      reasons.append(c.last_step().reason);
    }
    py::dict d;
    d["status"] = Words(status_);
    d["reason"] = reasons;
    d["z"] = z;
    d["alpha"] = alpha;
    d["v"] = ToNumpy(v);
    d["nussbaum_gains"] = ToNumpy(gains);
    d["phi_squared_norms"] = ToNumpy(phi2);
    d["chi"] = ToNumpy(chi);
    d["psi"] = ToNumpy(psi);
    d["omega"] = ToNumpy(omega);
    d["eta_r"] = ToNumpy(eta);
    d["min_margin"] = ToNumpyVector(margin);
    d["h"] = ToNumpyVector(h);
    return d;
  }

 private:
  Eigen::MatrixXd Initial() const {
    Eigen::MatrixXd a(size_, n_);
    for (int i = 0; i < n_; ++i) ctl_[i].InitialAdaptiveState(a.col(i));
    return a;
  }
  void Run(double t, const Eigen::MatrixXd& x, const Eigen::VectorXd& yr, const Eigen::MatrixXd& a,
           Eigen::Ref<Eigen::MatrixXd> d) {
    for (int i = 0; i < n_; ++i) ctl_[i].ComputeMessage(t, x.col(i).data(), board_->message(i));
    for (int i = 0; i < n_; ++i) {
      ctl_[i].SetAdaptiveState(a.col(i));
      const online::AgentInputs in{.time_s = t,
                                   .state = x.col(i).data(),
                                   .neighbours = board_->neighbours(i),
                                   .leader_weight = pinning_[i],
                                   .leader = yr.data()};
      status_[i] = ctl_[i].Step(in, ui_);
      u_.col(i) = ui_;
      d.col(i) = ctl_[i].AdaptiveStateDerivative();
    }
  }

  problems::Problem p_;
  int n_ = 0, order_ = 0, outputs_ = 0, inputs_ = 0, size_ = 0;
  Eigen::VectorXd pinning_;
  std::unique_ptr<online::MessageBoard> board_;  // sized once the options give n
  std::vector<online::NussbaumMimoController> ctl_;
  Eigen::MatrixXd u_;
  Eigen::VectorXd ui_;
  std::vector<Status> status_;
  EulerBetweenCalls euler_;
};

}  // namespace

void BindAdaptive(py::module_& m) {
  py::module_ o = m.attr("_online").cast<py::module_>();
  using Src = const std::string&;
  using Sets = const std::vector<std::string>&;
  py::class_<BacksteppingNetwork>(o, "AdaptiveBacksteppingNetwork")
      .def(py::init<Src, bool, Sets>(), py::arg("source"), py::arg("is_path"), py::arg("sets"))
      .def_property_readonly("num_agents", &BacksteppingNetwork::num_agents)
      .def_property_readonly("order", &BacksteppingNetwork::order)
      .def_property_readonly("adjacency", &BacksteppingNetwork::adjacency)
      .def_property_readonly("controller_state_sizes", &BacksteppingNetwork::sizes)
      .def("initial_controller_state", &BacksteppingNetwork::InitialState, py::arg("x"))
      .def("evaluate", &BacksteppingNetwork::Evaluate, py::arg("time_s"), py::arg("x"), py::arg("c"))
      .def("step", &BacksteppingNetwork::Step, py::arg("time_s"), py::arg("x"))
      .def_property("controller_state", &BacksteppingNetwork::State, &BacksteppingNetwork::SetState)
      .def_property_readonly("events", &BacksteppingNetwork::Events)
      .def_property_readonly("fired", &BacksteppingNetwork::Fired)
      .def_property_readonly("last", &BacksteppingNetwork::Last)
      .def("reset", &BacksteppingNetwork::Reset);
  py::class_<RbfnnNetwork>(o, "RbfnnFaultTolerantNetwork")
      .def(py::init<Src, bool, Sets>(), py::arg("source"), py::arg("is_path"), py::arg("sets"))
      .def_property_readonly("num_agents", &RbfnnNetwork::num_agents)
      .def_property_readonly("order", &RbfnnNetwork::order)
      .def_property_readonly("adjacency", &RbfnnNetwork::adjacency)
      .def_property_readonly("pinning", &RbfnnNetwork::pinning)
      .def("initial_estimates", &RbfnnNetwork::InitialEstimates)
      .def("messages", &RbfnnNetwork::Messages, py::arg("x"))
      .def("evaluate", &RbfnnNetwork::Evaluate, py::arg("time_s"), py::arg("x"), py::arg("y_r"), py::arg("estimates"))
      .def("step", &RbfnnNetwork::Step, py::arg("time_s"), py::arg("x"), py::arg("y_r"))
      .def_property("estimates", &RbfnnNetwork::Estimates, &RbfnnNetwork::SetEstimates)
      .def_property_readonly("estimate_derivatives", &RbfnnNetwork::Derivatives)
      .def_property_readonly("last", &RbfnnNetwork::Last)
      .def("reset", &RbfnnNetwork::Reset);
  py::class_<NussbaumNetwork>(o, "NussbaumMimoNetwork")
      .def(py::init<Src, bool, Sets>(), py::arg("source"), py::arg("is_path"), py::arg("sets"))
      .def_property_readonly("num_agents", &NussbaumNetwork::num_agents)
      .def_property_readonly("order", &NussbaumNetwork::order)
      .def_property_readonly("outputs", &NussbaumNetwork::outputs)
      .def_property_readonly("inputs", &NussbaumNetwork::inputs)
      .def_property_readonly("adaptive_state_size", &NussbaumNetwork::size)
      .def_property_readonly("adjacency", &NussbaumNetwork::adjacency)
      .def_property_readonly("pinning", &NussbaumNetwork::pinning)
      .def("initial_adaptive_state", &NussbaumNetwork::InitialState)
      .def("messages", &NussbaumNetwork::Messages, py::arg("time_s"), py::arg("x"))
      .def("evaluate", &NussbaumNetwork::Evaluate, py::arg("time_s"), py::arg("x"), py::arg("y_r"), py::arg("adaptive"))
      .def("step", &NussbaumNetwork::Step, py::arg("time_s"), py::arg("x"), py::arg("y_r"))
      .def_property("adaptive_state", &NussbaumNetwork::State, &NussbaumNetwork::SetState)
      .def_property_readonly("adaptive_state_derivative", &NussbaumNetwork::Derivative)
      .def_property_readonly("last", &NussbaumNetwork::Last)
      .def("reset", &NussbaumNetwork::Reset);
}

}  // namespace concord::python
