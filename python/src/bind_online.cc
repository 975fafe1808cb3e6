// concord.online / concord.robotarium: the online controllers stepped on
// numpy arrays (one column per agent), each set up once (checks, allocation)
// and then called per step with the GIL released.
//
//  * SingleIntegratorBarrierCertificate: the Robotarium's barrier certificate
//    (online/single_integrator_barrier.h, rows from the single-integrator kind
//    of zbf_rows.h), wrapped by concord.robotarium.create_*;
//  * ZbfQpFilter: the Chapter 6 ZBF-QP safety filter (6.24) for double
//    integrators (online/zbf_qp_controller.h), states 4×N, inputs 2×N;
//  * LqrConsensusController: the Chapter 6 nominal law (6.3) from its gains.

#include <pybind11/stl.h>

#include <cmath>
#include <memory>

#include "bindings.h"
#include "concord/gains/gains.h"
#include "concord/models/graph.h"
#include "concord/online/ismc_scaled_consensus_controller.h"
#include "concord/online/lqr_consensus_controller.h"
#include "concord/online/message_board.h"
#include "concord/online/single_integrator_barrier.h"
#include "concord/online/zbf_qp_controller.h"
#include "concord/problems/command_line_contract.h"
#include "numpy_args.h"

namespace concord::python {
namespace {

// ---- the Robotarium's barrier certificate ----------------------------------

class BarrierCertificate {
 public:
  BarrierCertificate(py::handle barrier_gain, py::handle safety_radius, py::handle magnitude_limit,
                     const std::string& mode, py::handle boundary_points) {
    o_.barrier_gain = ScalarArg(barrier_gain, "barrier_gain", /*positive=*/true);
    o_.safety_radius_m = ScalarArg(safety_radius, "safety_radius", true);
    o_.magnitude_limit = ScalarArg(magnitude_limit, "magnitude_limit", true);
    if (mode == "centralized")
      o_.mode = online::BarrierMode::kCentralized;
    else if (mode == "distributed")
      o_.mode = online::BarrierMode::kDistributed;
    else
      throw ArgValueError("mode must be 'centralized' or 'distributed', got '" + mode + "'");
    if (!boundary_points.is_none()) {
      const Eigen::VectorXd b = VectorArg(boundary_points, "boundary_points", 4);
      if (!(b[0] < b[1]) || !(b[2] < b[3]))
        throw ArgValueError(
            "boundary_points must be [x_min, x_max, y_min, y_max] with x_min < x_max and y_min < y_max");
      o_.boundary = true;
      o_.boundary_points = b;
    }
    std::string why;
    if (o_.Validate(&why) != Status::kSolved) throw ArgValueError(why);
  }

  py::object Call(py::handle dxi_obj, py::handle x_obj, bool diagnostics) {
    const std::vector<Eigen::Vector2d> dxi = PlanarArg(dxi_obj, "dxi");
    const std::vector<Eigen::Vector2d> x = PlanarArg(x_obj, "x", static_cast<long>(dxi.size()));
    std::vector<Eigen::Vector2d> u(dxi.size());
    {
      py::gil_scoped_release release;
      const int n = static_cast<int>(dxi.size());
      if (!set_up_ || n != c_.num_agents()) {
        std::string why;
        if (c_.Setup(n, o_, &why) != Status::kSolved) throw std::runtime_error("barrier certificate setup: " + why);
        set_up_ = true;
      }
      (void)c_.Apply(dxi, x, u);
    }
    py::array_t<double> out = ToNumpyPlanar(u);
    last_ = Diagnostics();
    if (!diagnostics) return out;
    return py::make_tuple(out, last_);
  }

  py::dict Diagnostics() const {
    const online::SingleIntegratorBarrierDiagnostics& d = c_.diagnostics();
    py::dict r;
    r["status"] = StatusWord(d.status);
    r["mode"] = o_.mode == online::BarrierMode::kCentralized ? "centralized" : "distributed";
    r["num_agents"] = d.num_agents;
    r["clipped"] = d.clipped;
    r["reach_radius"] = d.reach_radius_m;
    r["passes"] = d.passes;
    r["pair_rows"] = d.pair_rows;
    r["wall_rows"] = d.wall_rows;
    r["min_barrier"] = d.min_barrier;
    r["min_wall_barrier"] = d.min_wall_barrier;
    r["max_violation"] = d.max_violation;
    r["violations"] = d.violations;
    r["min_slack"] = d.min_slack;
    r["objective"] = d.objective;
    r["qp_iterations"] = d.qp_iterations;
    r["infeasible"] = d.infeasible;
    r["repaired"] = d.repaired;
    r["fallbacks"] = d.fallbacks;
    r["message"] = d.message;
    return r;
  }

  py::object last() const { return last_.is_none() ? py::object(py::none()) : last_; }
  const online::SingleIntegratorBarrierOptions& options() const { return o_; }

 private:
  online::SingleIntegratorBarrierOptions o_;
  online::SingleIntegratorBarrierCertificate c_;
  bool set_up_ = false;
  py::object last_ = py::none();
};

// ---- Chapter 6: the ZBF-QP filter for double integrators --------------------

void SplitStates(py::handle obj, const char* name, long n, std::vector<Eigen::Vector2d>& p,
                 std::vector<Eigen::Vector2d>& v) {
  const MatrixArg s(obj, name, 4, n);
  const auto S = s.ref();
  p.resize(S.cols());
  v.resize(S.cols());
  for (Eigen::Index j = 0; j < S.cols(); ++j) {
    p[j] = S.block<2, 1>(0, j);
    v[j] = S.block<2, 1>(2, j);
  }
}

class ZbfQpFilter {
 public:
  ZbfQpFilter(py::handle alpha, py::handle beta, py::handle safety_distance, py::handle gamma,
              py::handle sensing_radius, py::handle obstacles, bool enforce_velocity_limits,
              py::handle velocity_barrier_gain, const std::string& repair) {
    o_.alpha = ToStd(VectorArg(alpha, "alpha"));
    o_.beta = ToStd(VectorArg(beta, "beta", static_cast<long>(o_.alpha.size())));
    o_.safety_distance_m = ScalarArg(safety_distance, "safety_distance", true);
    o_.gamma = ScalarArg(gamma, "gamma", true);
    o_.sensing_radius_m = ScalarArg(sensing_radius, "sensing_radius", false, true);
    o_.enforce_velocity_limits = enforce_velocity_limits;
    o_.velocity_barrier_gain_per_s = ScalarArg(velocity_barrier_gain, "velocity_barrier_gain", true);
    if (repair == "neighbourhood")
      o_.repair = online::ZbfRepair::kNeighbourhood;
    else if (repair == "none")
      o_.repair = online::ZbfRepair::kNone;
    else
      throw ArgValueError("repair must be 'neighbourhood' or 'none', got '" + repair + "'");
    if (!obstacles.is_none()) {
      const MatrixArg ob(obstacles, "obstacles", 3, -1);  // rows: centre x, centre y, radius
      for (Eigen::Index j = 0; j < ob.cols(); ++j) {
        if (!(ob.ref()(2, j) >= 0.0))
          throw ArgValueError("obstacles must have radii (row 2) ≥ 0, got " + std::to_string(ob.ref()(2, j)) +
                              " in column " + std::to_string(j));
        o_.obstacles.push_back({ob.ref().block<2, 1>(0, j), ob.ref()(2, j)});
      }
    }
    if (o_.alpha.empty()) throw ArgValueError("alpha must have one entry per agent (at least one), got none");
    for (std::size_t i = 0; i < o_.alpha.size(); ++i) {
      if (!(o_.alpha[i] > 0.0))
        throw ArgValueError("alpha must be > 0, got " + std::to_string(o_.alpha[i]) + " at [" + std::to_string(i) +
                            "]");
      if (!(o_.beta[i] > 0.0))
        throw ArgValueError("beta must be > 0, got " + std::to_string(o_.beta[i]) + " at [" + std::to_string(i) + "]");
    }
    if (c_.Setup(static_cast<int>(o_.alpha.size()), o_) != Status::kSolved) throw ArgValueError(c_.message());
    n_ = static_cast<long>(o_.alpha.size());
    u_.resize(n_);
  }

  py::object Call(py::handle states, py::handle u_nominal, bool diagnostics) {
    std::vector<Eigen::Vector2d> p, v;
    SplitStates(states, "states", n_, p, v);
    const std::vector<Eigen::Vector2d> un = PlanarArg(u_nominal, "u_nominal", n_);
    Status s;
    {
      py::gil_scoped_release release;
      s = c_.Step(p, v, un, u_);
    }
    py::array_t<double> out = ToNumpyPlanar(u_);
    if (!diagnostics) return out;
    const online::ZbfStepStats& st = c_.stats();
    py::dict d;
    d["status"] = StatusWord(s);
    d["infeasible"] = st.infeasible;
    d["repaired"] = st.repaired;
    d["fallbacks"] = st.fallbacks;
    d["repair_groups"] = st.repair_groups;
    d["pair_constraints"] = st.pair_constraints;
    d["obstacle_constraints"] = st.obstacle_constraints;
    d["max_neighbours"] = st.max_neighbours;
    d["inside_margin"] = st.inside_margin;
    d["min_barrier"] = st.min_barrier;
    d["min_clearance"] = st.min_clearance_m;
    d["max_kkt_residual"] = st.max_kkt_residual;
    d["message"] = c_.message();
    return py::make_tuple(out, d);
  }
  long num_agents() const { return n_; }

 private:
  static std::vector<double> ToStd(const Eigen::VectorXd& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  }
  online::ZbfQpOptions o_;
  online::ZbfQpController c_;
  long n_ = 0;
  std::vector<Eigen::Vector2d> u_;
};

// ---- Chapter 6: the nominal LQR consensus law from its gains ----------------

class LqrConsensus {
 public:
  LqrConsensus(const gains::LqrConsensusGains& g, py::handle adjacency, py::handle pinning, py::handle offsets,
               bool directed) {
    if (g.K.rows() != 2 || g.K.cols() != 4)
      throw ArgValueError("gains.K must be 2×4 (planar double integrators), got " + std::to_string(g.K.rows()) + "×" +
                          std::to_string(g.K.cols()));
    const MatrixArg A(adjacency, "adjacency");
    if (A.rows() != A.cols() || A.rows() < 1)
      throw ArgValueError("adjacency must be N×N with N ≥ 1, got " + std::to_string(A.rows()) + "×" +
                          std::to_string(A.cols()));
    n_ = static_cast<long>(A.rows());
    const Eigen::VectorXd b = VectorArg(pinning, "pinning", n_);
    std::vector<Eigen::Vector2d> delta;
    if (!offsets.is_none()) delta = PlanarArg(offsets, "offsets", n_);
    const models::Graph graph = models::Graph::FromAdjacency(A.ref(), directed);  // std::invalid_argument → ValueError
    const Eigen::Matrix<double, 2, 4> K = g.K;
    if (c_.Setup(K, g.c, graph, b, delta) != Status::kSolved) throw ArgValueError(c_.message());
    u_.resize(n_);
  }
  py::array_t<double> Call(py::handle states, py::handle leader) {
    std::vector<Eigen::Vector2d> p, v;
    SplitStates(states, "states", n_, p, v);
    const Eigen::VectorXd r = VectorArg(leader, "leader", 4);
    const Status s = c_.Compute(p, v, r.head<2>(), r.tail<2>(), u_);
    if (s != Status::kSolved) throw ArgValueError(c_.message());
    return ToNumpyPlanar(u_);
  }

 private:
  online::LqrConsensusController c_;
  long n_ = 0;
  std::vector<Eigen::Vector2d> u_;
};

// ---- Chapter 2: event-triggered ISMC scaled consensus from its gains ---------

// N agents' controllers (2.10), (2.28) with the gains of an IsmcGains and one
// message board: step(x) runs every agent's event decision (Observe, then
// Post) and then every Step, as examples/chapter2_ismc.cc does.
class IsmcNetwork {
 public:
  IsmcNetwork(const gains::IsmcGains& g, py::handle adjacency, py::handle scales, py::handle omega,
              py::handle boundary_layer, py::handle disturbance_bound, int max_delay_steps, bool periodic) {
    const MatrixArg A(adjacency, "adjacency");
    if (A.rows() != A.cols() || A.rows() < 1)
      throw ArgValueError("adjacency must be N×N with N ≥ 1, got " + std::to_string(A.rows()) + "×" +
                          std::to_string(A.cols()));
    n_ = static_cast<int>(A.rows());
    const Eigen::VectorXd alpha = VectorArg(scales, "scales", n_);
    if (max_delay_steps < 0) throw ArgValueError("max_delay_steps must be ≥ 0, got " + std::to_string(max_delay_steps));
    const bool directed = !A.ref().isApprox(A.ref().transpose(), 0.0);  // exactly symmetric: undirected
    graph_ = models::Graph::FromAdjacency(A.ref(), directed);
    online::IsmcScaledConsensusOptions o;
    o.model.A = g.A, o.model.A_d = g.Ad, o.model.B = g.B, o.model.D = g.D;
    o.M = g.M, o.K = g.K, o.Psi = g.Psi, o.epsilon = g.epsilon;
    const long m = static_cast<long>(g.B.cols());
    o.Omega = MatrixArg(omega, "omega", m, m).ref();
    o.boundary_layer = ScalarArg(boundary_layer, "boundary_layer", /*positive=*/true);
    o.disturbance_bound = ScalarArg(disturbance_bound, "disturbance_bound", false, /*non_negative=*/true);
    o.scales = alpha;
    o.max_delay_steps = max_delay_steps;
    o.periodic = periodic;
    ctl_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      o.agent_index = i;
      if (ctl_[i].Setup(o) != Status::kSolved) throw ArgValueError(ctl_[i].message());
    }
    board_ = std::make_unique<online::MessageBoard>(graph_, static_cast<int>(g.A.rows()));
    u_.assign(n_, Eigen::VectorXd::Zero(m));
    transmitted_.assign(n_, 0);
    nx_ = static_cast<long>(g.A.rows());
    nu_ = m;
  }

  // u (m×N) for the states x (n×N) at step time t with the delay d(k) ≥ 0.
  py::array_t<double> Step(py::handle x_obj, double time_s, double delay) {
    const MatrixArg x(x_obj, "x", nx_, n_);
    if (!std::isfinite(delay) || delay < 0.0)
      throw ArgValueError("delay must be finite and ≥ 0, got " + std::to_string(delay));
    const Eigen::MatrixXd X = x.ref();  // column i: agent i's state, contiguous
    Status worst = Status::kSolved;
    {
      py::gil_scoped_release release;
      for (int i = 0; i < n_; ++i) {  // event decisions (2.10) first, then the exchange
        Status s = ctl_[i].SetDelay(delay);
        if (s == Status::kSolved) s = ctl_[i].Observe(X.col(i).data());
        if (s != Status::kSolved) worst = s;
        board_->Post(i, ctl_[i]);
        transmitted_[i] = ctl_[i].transmitted_this_step();
      }
      for (int i = 0; i < n_; ++i) {
        const online::AgentInputs in{.time_s = time_s, .state = X.col(i).data(), .neighbours = board_->neighbours(i)};
        const Status s = ctl_[i].Step(in, u_[i]);  // (2.28)
        if (s != Status::kSolved) worst = s;
      }
    }
    last_status_ = worst;
    Eigen::MatrixXd U(nu_, n_);
    for (int i = 0; i < n_; ++i) U.col(i) = u_[i];
    return ToNumpy(U);
  }
  std::vector<int> transmitted() const { return std::vector<int>(transmitted_.begin(), transmitted_.end()); }
  std::string status() const { return StatusWord(last_status_); }
  void Reset() {
    for (auto& c : ctl_) c.Reset();
  }

 private:
  int n_ = 0;
  long nx_ = 0, nu_ = 0;
  models::Graph graph_;
  std::vector<online::IsmcScaledConsensusController> ctl_;
  std::unique_ptr<online::MessageBoard> board_;
  std::vector<Eigen::VectorXd> u_;
  std::vector<unsigned char> transmitted_;
  Status last_status_ = Status::kSolved;
};

}  // namespace

void BindOnline(py::module_& m) {
  py::module_ o = m.def_submodule("_online", "Online controllers on numpy arrays (wrapped by concord.online)");
  py::class_<BarrierCertificate>(o, "SingleIntegratorBarrierCertificate")
      .def(py::init<py::handle, py::handle, py::handle, const std::string&, py::handle>(), py::arg("barrier_gain"),
           py::arg("safety_radius"), py::arg("magnitude_limit"), py::arg("mode"), py::arg("boundary_points"))
      .def("__call__", &BarrierCertificate::Call, py::arg("dxi"), py::arg("x"), py::arg("diagnostics") = false)
      .def_property_readonly("last_diagnostics", &BarrierCertificate::last)
      .def_static("reach_radius", &online::SingleIntegratorBarrierCertificate::ReachRadius, py::arg("barrier_gain"),
                  py::arg("safety_radius"), py::arg("max_input_norm"));
  py::class_<ZbfQpFilter>(o, "ZbfQpFilter")
      .def(py::init<py::handle, py::handle, py::handle, py::handle, py::handle, py::handle, bool, py::handle,
                    const std::string&>(),
           py::arg("alpha"), py::arg("beta"), py::arg("safety_distance"), py::arg("gamma"), py::arg("sensing_radius"),
           py::arg("obstacles"), py::arg("enforce_velocity_limits"), py::arg("velocity_barrier_gain"),
           py::arg("repair"))
      .def("__call__", &ZbfQpFilter::Call, py::arg("states"), py::arg("u_nominal"), py::arg("diagnostics") = false)
      .def_property_readonly("num_agents", &ZbfQpFilter::num_agents);
  py::class_<LqrConsensus>(o, "LqrConsensusController")
      .def(py::init<const gains::LqrConsensusGains&, py::handle, py::handle, py::handle, bool>(), py::arg("gains"),
           py::arg("adjacency"), py::arg("pinning"), py::arg("offsets"), py::arg("directed"))
      .def("__call__", &LqrConsensus::Call, py::arg("states"), py::arg("leader"));
  py::class_<IsmcNetwork>(o, "IsmcNetwork")
      .def(py::init<const gains::IsmcGains&, py::handle, py::handle, py::handle, py::handle, py::handle, int, bool>(),
           py::arg("gains"), py::arg("adjacency"), py::arg("scales"), py::arg("omega"), py::arg("boundary_layer"),
           py::arg("disturbance_bound"), py::arg("max_delay_steps"), py::arg("periodic"))
      .def("step", &IsmcNetwork::Step, py::arg("x"), py::arg("time_s"), py::arg("delay"))
      .def_property_readonly("transmitted", &IsmcNetwork::transmitted)
      .def_property_readonly("status", &IsmcNetwork::status)
      .def("reset", &IsmcNetwork::Reset);
}

}  // namespace concord::python
