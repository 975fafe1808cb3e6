// The agent model kinds of the thesis (fixed names, issue 2). Each kind's
// parameters may be given once in `model` (shared) or per agent in
// `agents[i]` (overriding). The dynamics live in models/; these schemas
// only describe the data.

#include <cmath>

#include "concord/problems/scenario_registry.h"

namespace concord::problems {
namespace {

Schema FaultSchema() {
  Schema s("actuator fault (4.3) u^F = ρ(t)·ω + h(t), switched on at start_s; t is absolute time");
  s.String("kind", "Table 4.1 kind")
      .Required()
      .Choices({"loss_of_effectiveness", "bias", "loss_of_effectiveness_with_bias"});
  s.Number("start_s", "time the fault starts, s").NonNegative().Required();
  s.Number("rho_offset", "ρ(t) = rho_offset + rho_amplitude·sin(rho_frequency_rad_s·t)").Default(1.0);
  s.Number("rho_amplitude", "amplitude of ρ(t)").Default(0.0);
  s.Number("rho_frequency_rad_s", "angular frequency of ρ(t), rad/s").Default(0.0);
  s.Number("h_offset", "h(t) = h_offset + h_amplitude·sin(h_frequency_rad_s·t) + h_slope·t").Default(0.0);
  s.Number("h_amplitude", "amplitude of h(t)").Default(0.0);
  s.Number("h_frequency_rad_s", "angular frequency of h(t), rad/s").Default(0.0);
  s.Number("h_slope", "slope of h(t) per second (unbounded when ≠ 0)").Default(0.0);
  return s;
}

const bool kRegistered = [] {
  {
    ModelKind k;
    k.name = "linear_delay_discrete";
    k.equation = "(2.1), (2.31)";
    k.doc = "x(k+1) = A x(k) + A_d x(k − d(k)) + B u(k) + D w(k)";
    Schema& s = k.parameters;
    s.Matrix("A", "n", "n", "state matrix A of (2.1)").Required();
    s.Matrix("Ad", "n", "n", "delayed-state matrix A_d of (2.1)").Required();
    s.Matrix("B", "n", "m", "input matrix B of (2.1)").Required();
    s.Matrix("D", "n", "p", "disturbance matrix D of (2.1) (p columns = p disturbance channels)").Required();
    Field dist;
    dist.type = FieldType::kString;
    dist.choices = {"abs_sin_k", "abs_cos_k", "zero"};
    Field& d = s.List("disturbance", dist, "signal of each column of D: abs_sin_k = |sin k|, abs_cos_k = |cos k|");
    d.rows = Dim("p");
    d.required = true;
    s.Int("delay_max_steps", "largest simulated delay ⌊τ_M⌋ in steps; d(k) ∈ [0, delay_max_steps]")
        .NonNegative()
        .Required();
    s.String("delay_profile", "the delay signal before rounding: abs_sin_k = |sin k|, zero = no delay")
        .Choices({"abs_sin_k", "zero"})
        .Default("abs_sin_k");
    s.String("delay_rounding", "how the real delay becomes an integer number of steps")
        .Choices({"round", "floor", "ceil"})
        .Default("round");
    s.Number("history_value", "x_i(k) for k < 0 is x_i(0) times this (φ(k) of (2.1))").Default(1.0);
    Schema reactor("continuous two-stage reactor (2.30) for the discretisation check");
    for (const char* name :
         {"theta1", "theta2", "k1", "k2", "R1", "R2", "V1", "V2", "F2", "delta1", "delta2", "sample_period_s"})
      reactor.Number(name, std::string("parameter ") + name + " of (2.30)").Required().Positive();
    s.Map("reactor_2_30", reactor, "the continuous model (2.30) the matrices came from (documentation, checks)")
        .DefaultDoc("absent");
    k.state_dim = Dim("n");
    k.input_dim = Dim("m");
    RegisterModelKind(std::move(k));
  }
  {
    ModelKind k;
    k.name = "manipulator";
    k.equation = "(3.49), hysteresis (3.50)";
    k.doc = "ẋ1 = x2, ẋ2 = u(ω)/M − (m/(2M)) l g sin x1 + d(t); u from the backlash-like hysteresis (3.50)";
    Schema& s = k.parameters;
    s.Number("inertia_M", "moment of inertia M_i").Positive().Required();
    s.Number("mass_m", "link mass m_i, kg").Positive().Required();
    s.Number("length_l", "link length l_i, m").Positive().Required();
    s.Number("gravity", "g, m/s²").Positive().Default(9.8);
    s.Number("hysteresis_a", "a_i of (3.50)").Positive().Required();
    s.Number("hysteresis_c", "c_i of (3.50)").Positive().Required();
    s.Number("hysteresis_H", "H_i of (3.50)").Required();
    s.Number("hysteresis_u0", "hysteresis output u_i(0)").Default(0.0);
    s.String("disturbance", "d_i(t): cos_t_x2 = cos(t)·x_{i,2} (Section 3.5), zero")
        .Choices({"cos_t_x2", "zero"})
        .Default("cos_t_x2");
    k.state_dim = 2;
    k.input_dim = 1;
    RegisterModelKind(std::move(k));
  }
  {
    ModelKind k;
    k.name = "reactor_ch4";
    k.equation = "(4.44)";
    k.doc =
        "ẋ1 = −x1/T1 − C1 x1 + (1 − R2)/v1 x2 + 0.6 sin x1, ẋ2 = −x2/T2 − C2 x2 + g/v2 u^F + x1 + 0.1 x2 "
        "(f_{i,1}, f_{i,2} of Section 4.4)";
    Schema& s = k.parameters;
    s.Number("T1", "residence time T_{i,1}").Positive().Required();
    s.Number("T2", "residence time T_{i,2}").Positive().Required();
    s.Number("C1", "reaction constant C_{i,1}").Required();
    s.Number("C2", "reaction constant C_{i,2}").Required();
    s.Number("v1", "volume v_{i,1}").Positive().Required();
    s.Number("v2", "volume v_{i,2}").Positive().Required();
    s.Number("R2", "recycle flow rate R_{i,2}").Required();
    s.Number("g", "feed rate g_i").Positive().Required();
    s.Map("fault", FaultSchema(), "actuator fault of this agent").DefaultDoc("absent (healthy actuator)");
    s.Bool("faults_enabled", "false: ignore every fault (the fault-free comparison run)").Default(true);
    k.state_dim = 2;
    k.input_dim = 1;
    RegisterModelKind(std::move(k));
  }
  {
    ModelKind k;
    k.name = "mimo_strict_feedback";
    k.equation = "(5.1), Section 5.4";
    k.doc =
        "ẋ1 = x2, ẋ2 = g(x, t) u + f(x) + d(t), x1, x2 ∈ R²; case1: g = diag(1 + x11², 1 + x12²) (2 inputs), "
        "case2: g = [2 + 0.2 sin t, 1, 0; 0, 2 + 0.2 sin t, 1] (3 inputs)";
    Schema& s = k.parameters;
    s.String("case", "which Section 5.4 system").Choices({"case1", "case2"}).Required();
    s.Number("gain_sign", "multiplies g (−1 flips the control direction; the controller is not told)").Default(1.0);
    k.state_dim = 4;
    k.input_dim = 2;
    k.input_dim_from_model = [](const nlohmann::json& model) {
      return model.value("case", std::string("case1")) == "case2" ? 3 : 2;
    };
    RegisterModelKind(std::move(k));
  }
  {
    ModelKind k;
    k.name = "double_integrator";
    k.equation = "(6.1)";
    k.doc = "planar double integrator: x = [p_x, p_y, v_x, v_y], u = acceleration";
    Schema& s = k.parameters;
    s.Number("max_acceleration", "α_i: ‖u_i‖∞ ≤ α_i, m/s²").Positive().Required();
    s.Number("max_speed", "β_i: ‖v_i‖∞ ≤ β_i, m/s").Positive().Required();
    k.state_dim = 4;
    k.input_dim = 2;
    RegisterModelKind(std::move(k));
  }
  {
    // The third-order example of the Chapter 3 runner (n = 3 for (3.1)).
    ModelKind k;
    k.name = "strict_feedback_3rd_example";
    k.equation = "(3.1) with n = 3";
    k.doc =
        "ẋ1 = x2 + θ1 sin x1, ẋ2 = x3, ẋ3 = b u(ω) + θ2 sin x2 + d_amplitude·sin t; u from the hysteresis (3.2) "
        "(the third-order example of the Chapter 3 runner)";
    Schema& s = k.parameters;
    s.Vector("theta", 2, "θ_i = (θ_1, θ_2), unknown to the controller").Required();
    s.Number("b", "control gain b_i (≠ 0, sign known)").Required();
    s.Number("d_amplitude", "d_i(t) = d_amplitude·sin t").Default(0.0);
    s.Number("hysteresis_a", "a_i of (3.2)").Positive().Required();
    s.Number("hysteresis_c", "c_i of (3.2)").Positive().Required();
    s.Number("hysteresis_H", "H_i of (3.2)").Required();
    s.Number("hysteresis_u0", "hysteresis output u_i(0)").Default(0.0);
    k.state_dim = 3;
    k.input_dim = 1;
    RegisterModelKind(std::move(k));
  }
  return true;
}();

}  // namespace
}  // namespace concord::problems
