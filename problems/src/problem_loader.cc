#include "concord/problems/problem_loader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "concord/io/input_file.h"
#include "concord/io/input_limits.h"
#include "concord/problems/scenario_registry.h"
#include "concord/problems/scenario_runner.h"
#include "concord/problems/thesis_claim.h"
#include "internal/set_path.h"
#include "internal/yaml_budget.h"
#include "internal/yaml_validator.h"

namespace concord::problems {

using internal::Child;
using internal::Fail;
using internal::ValidationContext;

namespace {

Schema TimeSchema() {
  Schema s("time grid: step_s and exactly one of steps / horizon_s");
  s.Number("step_s", "sample period of a discrete-time model; control and output period of a continuous one, s")
      .Required()
      .Positive();
  s.Int("steps", "number of steps (give this or horizon_s)")
      .Min(1)
      .Max(static_cast<double>(io::kMaxSteps))
      .DefaultDoc("horizon_s / step_s");
  s.Number("horizon_s", "simulated time, s (give this or steps; a whole number of steps)")
      .Positive()
      .DefaultDoc("steps · step_s");
  return s;
}

Schema GraphSchema() {
  Schema s("communication graph; agents are numbered from 0; a_ij > 0 when agent i receives from agent j");
  s.Bool("directed", "true: edges are one-way (from → to); false: each edge is both ways").Required();
  s.List("edges", VectorElement(Dim()),
         "edge list [from, to] or [from, to, weight] (weight > 0, default 1); give this or generator")
      .DefaultDoc("absent (use generator)");
  s.String("generator", "generated graph instead of an edge list")
      .Choices({"ring", "complete", "path", "star", "random_geometric"})
      .DefaultDoc("absent (use edges)");
  s.Int("centre", "star: the centre agent").NonNegative().Default(0);
  s.Number("radius", "random_geometric: connection radius in the unit square")
      .Positive()
      .DefaultDoc("required for random_geometric");
  s.Int("seed", "random_geometric: random seed").NonNegative().DefaultDoc("required for random_geometric");
  s.Vector("b", "N", "leader pinning gains b_i ≥ 0 (b_i > 0: agent i hears the leader); B = diag(b)")
      .NonNegative()
      .DefaultDoc("absent (no leader)");
  return s;
}

Schema LeaderSchema() {
  Schema s(
      "leader: a set-point or a sinusoid y_r,k(t) = offset_k + amplitude_k·sin(frequency_rad_s_k·t + phase_rad_k)");
  s.String("kind", "leader signal").Required().Choices({"setpoint", "sinusoid"});
  s.Vector("value", "r", "setpoint: the constant leader value (state or output, as the controller documents)")
      .DefaultDoc("required for setpoint");
  s.Vector("offset", "r", "sinusoid: constant part").DefaultDoc("required for sinusoid");
  s.Vector("amplitude", "r", "sinusoid: amplitude").DefaultDoc("zeros");
  s.Vector("frequency_rad_s", "r", "sinusoid: angular frequency, rad/s").DefaultDoc("zeros");
  s.Vector("phase_rad", "r", "sinusoid: phase, rad (π/2 turns sin into cos)").DefaultDoc("zeros");
  return s;
}

Schema OutputSchema() {
  Schema s("what simulate / reproduce write");
  s.Int("csv_every", "write every k-th sample to the CSV time series").Min(1).Default(1);
  s.Bool("figures", "write SVG figures").Default(true);
  s.Number("reproduce_horizon_s",
           "simulated time `concord reproduce` uses for this scenario instead of time.horizon_s (for scenarios too "
           "slow for the report; summary.json of the report says which horizon ran), s")
      .Positive()
      .DefaultDoc("time.horizon_s");
  return s;
}

// The parameters with `required` off (checked after merging model and agents);
// `keep_defaults` false for the per-agent copy, so that only values an agent
// gives override the shared ones.
Schema OptionalCopy(const Schema& params, bool keep_defaults) {
  Schema out;
  for (Field f : params.fields()) {
    f.required = false;
    if (!keep_defaults) {
      f.default_value = nullptr;
      f.default_doc = "the model section's value";
    }
    out.Add(std::move(f));
  }
  return out;
}

std::string KindOf(const YAML::Node& root, const char* section) {
  YAML::Node s = Child(root, section);
  YAML::Node k = Child(s, "kind");
  return k.IsDefined() && k.IsScalar() ? k.Scalar() : std::string();
}

// ---- --set ----------------------------------------------------------------
using PathToken = internal::SetPathToken;

std::vector<PathToken> ParsePath(const std::string& path, const std::string& text) {
  return internal::ParseSetPath(path, text);
}

void ApplySet(YAML::Node& root, const SetOverride& set) {
  const std::vector<PathToken> tokens = ParsePath(set.path, set.text);
  YAML::Node value;
  const std::string source = "--set " + set.text;
  internal::CheckYamlBudget(set.value, source, set.path);
  try {
    value = YAML::Load(set.value);
  } catch (const YAML::Exception& e) {
    throw InputError::At(set.path, source + ": value is not valid YAML flow: " + e.msg);
  }
  internal::ValidationContext value_ctx;
  value_ctx.source = source;
  internal::CheckDuplicateKeys(value_ctx, value, set.path);
  YAML::Node cur = root;
  std::string walked;
  for (size_t t = 0; t < tokens.size(); ++t) {
    const PathToken& tok = tokens[t];
    const bool last = t + 1 == tokens.size();
    if (tok.key.empty()) {
      if (!cur.IsSequence())
        throw InputError::At(set.path,
                             "--set " + set.text + ": " + walked + " is not a list in the file, cannot index it");
      if (tok.index >= cur.size())
        throw InputError::At(set.path, "--set " + set.text + ": index " + std::to_string(tok.index) +
                                           " out of range (" + walked + " has " + std::to_string(cur.size()) +
                                           " entries)");
      walked += "[" + std::to_string(tok.index) + "]";
      if (last) {
        cur[tok.index] = value;
      } else {
        YAML::Node next = cur[tok.index];
        cur.reset(next);
      }
    } else {
      if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap())
        throw InputError::At(set.path, "--set " + set.text + ": " + (walked.empty() ? "top level" : walked) +
                                           " is not a map in the file");
      walked = walked.empty() ? tok.key : walked + "." + tok.key;
      if (last) {
        cur[tok.key] = value;
      } else {
        YAML::Node next = cur[tok.key];
        cur.reset(next);
      }
    }
  }
}

// Checks that a --set path names a field of the schema.
void CheckSetPath(const Schema& root, const SetOverride& set, const std::string& controller_kind) {
  const std::vector<PathToken> tokens = ParsePath(set.path, set.text);
  const Schema* schema = &root;
  const Field* field = nullptr;
  std::string walked;
  int matrix_index_depth = 0;
  for (const PathToken& tok : tokens) {
    if (tok.key.empty()) {
      walked += "[" + std::to_string(tok.index) + "]";
      if (field != nullptr && field->type == FieldType::kList) {
        field = field->element.get();
        schema = field->type == FieldType::kMap ? field->children.get() : nullptr;
        continue;
      }
      if (field != nullptr && field->type == FieldType::kVector && matrix_index_depth == 0) {
        matrix_index_depth = 2;  // a number: nothing below
        continue;
      }
      if (field != nullptr && field->type == FieldType::kMatrix && matrix_index_depth < 2) {
        ++matrix_index_depth;
        continue;
      }
      throw InputError::At(set.path, "--set " + set.text + ": " + walked + " cannot be indexed (it is not a list)");
    }
    if (schema == nullptr || matrix_index_depth > 0)
      throw InputError::At(set.path, "--set " + set.text + ": " + walked + " has no fields (it is not a map)");
    const Field* f = schema->Find(tok.key);
    const std::string here = walked.empty() ? tok.key : walked + "." + tok.key;
    if (f == nullptr) {
      std::string known;
      for (const Field& k : schema->fields()) known += (known.empty() ? "" : ", ") + k.name;
      std::string extra;
      if (here.rfind("controller.", 0) == 0 || here.rfind("design.", 0) == 0)
        extra = " for controller kind '" + controller_kind + "'";
      throw InputError::At(
          set.path, "--set " + set.text + ": unknown field '" + here + "'" + extra + " (known here: " + known + ")");
    }
    walked = here;
    field = f;
    schema = f->type == FieldType::kMap ? f->children.get() : nullptr;
  }
}

int DimValue(const ValidationContext& ctx, const Dim& d) {
  if (d.fixed >= 0) return d.fixed;
  auto it = ctx.dims.find(d.symbol);
  return it == ctx.dims.end() ? 0 : it->second.value;
}

Problem Build(const YAML::Node& root, ValidationContext& ctx, const std::string& source) {
  const std::string model_kind = KindOf(root, "model");
  const std::string controller_kind = KindOf(root, "controller");
  const Schema schema = ProblemSchema(model_kind, controller_kind);
  // Before anything is built for them (the graph is dense, N×N).
  if (const YAML::Node agents = Child(root, "agents");
      agents.IsSequence() && agents.size() > static_cast<size_t>(io::kMaxAgents))
    Fail(ctx, agents, "agents",
         "at most " + std::to_string(io::kMaxAgents) + " agents (the limit io::kMaxAgents: the graph is stored dense)",
         std::to_string(agents.size()));
  nlohmann::json tree = internal::ValidateMap(ctx, root, schema, "");
  // An absent design section is an empty one, so its required fields are missing.
  if (!tree.contains("design"))
    tree["design"] = internal::ValidateMap(ctx, YAML::Node(YAML::NodeType::Map),
                                           FindControllerKind(controller_kind)->design, "design");

  Problem p;
  p.source = source;
  p.tree = tree;
  p.name = tree["name"].get<std::string>();
  p.description = tree.value("description", std::string());
  p.chapter = tree["chapter"].get<int>();

  // time
  const nlohmann::json& time = tree["time"];
  const YAML::Node time_node = Child(root, "time");
  p.time.step_s = time["step_s"].get<double>();
  const bool has_steps = time.contains("steps"), has_horizon = time.contains("horizon_s");
  if (has_steps == has_horizon)
    Fail(ctx, time_node, "time", "give exactly one of steps and horizon_s", has_steps ? "both" : "neither");
  if (has_steps) {
    p.time.steps = time["steps"].get<int>();
    p.time.horizon_s = p.time.steps * p.time.step_s;
  } else {
    const double h = time["horizon_s"].get<double>();
    const double k = h / p.time.step_s;
    if (!(k <= static_cast<double>(io::kMaxSteps)))
      Fail(ctx, Child(time_node, "horizon_s"), "time.horizon_s",
           "must be at most " + std::to_string(io::kMaxSteps) + " steps of step_s (the limit io::kMaxSteps)",
           internal::Render(Child(time_node, "horizon_s")) + " / " + internal::Render(Child(time_node, "step_s")) +
               " = " + internal::NumberText(k) + " steps");
    if (std::abs(k - std::round(k)) > 1e-9 * std::max(1.0, k) || std::round(k) < 1)
      Fail(ctx, Child(time_node, "horizon_s"), "time.horizon_s", "must be a whole number (≥ 1) of steps of step_s",
           std::to_string(h) + " / " + std::to_string(p.time.step_s) + " = " + std::to_string(k));
    p.time.steps = static_cast<int>(std::round(k));
    p.time.horizon_s = h;
  }

  // model and agents
  const ModelKind* mk = FindModelKind(model_kind);
  p.model_kind = model_kind;
  p.model = tree["model"];
  const YAML::Node agents_node = Child(root, "agents");
  if (tree["agents"].empty()) Fail(ctx, agents_node, "agents", "needs at least one agent", "an empty list");
  for (size_t i = 0; i < tree["agents"].size(); ++i) {
    const nlohmann::json& a = tree["agents"][i];
    AgentSpec agent;
    agent.x0 = JsonToVector(a["x0"]);
    nlohmann::json params = nlohmann::json::object();
    for (const Field& f : mk->parameters.fields()) {
      if (a.contains(f.name)) {
        params[f.name] = a[f.name];
      } else if (p.model.contains(f.name)) {
        params[f.name] = p.model[f.name];
      } else if (f.required) {
        Fail(ctx, agents_node[i], internal::IndexPath("agents", i) + "." + f.name,
             "missing required model parameter (" + f.TypeText() + "; give it in model or in every agent)");
      }
    }
    agent.parameters = std::move(params);
    p.agents.push_back(std::move(agent));
  }
  p.state_dim = DimValue(ctx, mk->state_dim);
  p.input_dim = mk->input_dim_from_model ? mk->input_dim_from_model(p.model) : DimValue(ctx, mk->input_dim);

  // graph
  const nlohmann::json& g = tree["graph"];
  const YAML::Node graph_node = Child(root, "graph");
  const int n = p.num_agents();
  const bool directed = g["directed"].get<bool>();
  const bool has_edges = g.contains("edges"), has_gen = g.contains("generator");
  if (has_edges == has_gen)
    Fail(ctx, graph_node, "graph", "give exactly one of edges and generator", has_edges ? "both" : "neither");
  try {
    if (has_edges) {
      std::vector<models::Edge> edges;
      const YAML::Node edges_node = Child(graph_node, "edges");
      for (size_t e = 0; e < g["edges"].size(); ++e) {
        const nlohmann::json& row = g["edges"][e];
        const std::string path = internal::IndexPath("graph.edges", e);
        if (row.size() != 2 && row.size() != 3)
          Fail(ctx, edges_node[e], path, "expected [from, to] or [from, to, weight]",
               std::to_string(row.size()) + " numbers");
        models::Edge edge;
        for (int k = 0; k < 2; ++k) {
          const double v = row[k].get<double>();
          if (v != std::floor(v) || v < 0 || v >= n)
            Fail(ctx, edges_node[e], path,
                 std::string(k == 0 ? "from" : "to") + " must be an agent index in [0, " + std::to_string(n - 1) + "]",
                 internal::Render(edges_node[e]));
          (k == 0 ? edge.from : edge.to) = static_cast<int>(v);
        }
        edge.weight = row.size() == 3 ? row[2].get<double>() : 1.0;
        if (!(edge.weight > 0)) Fail(ctx, edges_node[e], path, "weight must be > 0", internal::Render(edges_node[e]));
        if (edge.from == edge.to) Fail(ctx, edges_node[e], path, "no self-loops", internal::Render(edges_node[e]));
        edges.push_back(edge);
      }
      p.graph = models::Graph::FromEdges(n, edges, directed);
      p.graph_kind = "edges";
    } else {
      const std::string gen = g["generator"].get<std::string>();
      p.graph_kind = gen;
      if (gen == "ring") {
        p.graph = models::MakeRing(n, directed);
      } else if (gen == "complete") {
        p.graph = models::MakeComplete(n, directed);
      } else if (gen == "path") {
        p.graph = models::MakePath(n, directed);
      } else if (gen == "star") {
        const int centre = g["centre"].get<int>();
        if (centre >= n)
          Fail(ctx, Child(graph_node, "centre"), "graph.centre", "must be an agent index < " + std::to_string(n),
               std::to_string(centre));
        p.graph = models::MakeStar(n, centre, directed);
      } else {
        if (directed)
          Fail(ctx, Child(graph_node, "directed"), "graph.directed", "random_geometric is undirected", "true");
        if (!g.contains("radius")) Fail(ctx, graph_node, "graph.radius", "required for random_geometric");
        if (!g.contains("seed")) Fail(ctx, graph_node, "graph.seed", "required for random_geometric");
        p.graph = models::MakeRandomGeometric(n, g["radius"].get<double>(), g["seed"].get<std::uint64_t>());
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    Fail(ctx, graph_node, "graph", std::string("invalid graph: ") + e.what());
  }
  if (g.contains("b")) p.graph.SetPinning(JsonToVector(g["b"]));

  // leader
  if (tree.contains("leader")) {
    const nlohmann::json& l = tree["leader"];
    const YAML::Node leader_node = Child(root, "leader");
    LeaderSpec leader;
    leader.kind = l["kind"].get<std::string>();
    if (leader.kind == "setpoint") {
      if (!l.contains("value")) Fail(ctx, leader_node, "leader.value", "required for kind setpoint");
      for (const char* k : {"offset", "amplitude", "frequency_rad_s", "phase_rad"})
        if (l.contains(k)) Fail(ctx, Child(leader_node, k), std::string("leader.") + k, "only for kind sinusoid");
      leader.signal = JsonToSignal(l["value"]);
    } else {
      if (!l.contains("offset")) Fail(ctx, leader_node, "leader.offset", "required for kind sinusoid");
      if (l.contains("value")) Fail(ctx, Child(leader_node, "value"), "leader.value", "only for kind setpoint");
      leader.signal = JsonToSignal(l);
    }
    p.leader = leader;
  }

  // controller
  const ControllerKind* ck = FindControllerKind(controller_kind);
  p.controller_kind = controller_kind;
  p.controller = tree["controller"];
  p.design = tree["design"];
  p.output = tree["output"];
  if (tree.contains("thesis_claims")) {
    try {
      CheckThesisClaims(tree["thesis_claims"]);
    } catch (const InputError& e) {
      throw InputError::At(e.field(), source + ": " + e.what());
    }
  }
  for (const auto& [sym, bound] : ctx.dims) p.dims[sym] = bound.value;

  const YAML::Node model_node = Child(root, "model");
  if (!ck->model_kinds.empty() &&
      std::find(ck->model_kinds.begin(), ck->model_kinds.end(), model_kind) == ck->model_kinds.end()) {
    std::string list;
    for (const auto& m : ck->model_kinds) list += (list.empty() ? "" : ", ") + m;
    Fail(ctx, Child(model_node, "kind"), "model.kind",
         "controller kind '" + controller_kind + "' works with model kind " + list, "'" + model_kind + "'");
  }
  if (ck->needs_leader && !p.leader)
    Fail(ctx, root, "leader", "required by controller kind '" + controller_kind + "' (missing)");
  const std::string need =
      "controller kind '" + controller_kind + "' needs " + GraphRequirementText(ck->graph_requirement);
  switch (ck->graph_requirement) {
    case GraphRequirement::kNone:
      break;
    case GraphRequirement::kUndirectedConnected:
      if (p.graph.directed()) Fail(ctx, Child(graph_node, "directed"), "graph.directed", need, "true");
      if (!p.graph.IsConnected()) Fail(ctx, graph_node, "graph", need, "a graph that is not connected");
      break;
    case GraphRequirement::kStronglyConnected:
      if (!p.graph.IsStronglyConnected())
        Fail(ctx, graph_node, "graph", need, "a graph that is not strongly connected");
      break;
    case GraphRequirement::kSpanningTreeFromLeader:
      if (!p.graph.has_leader()) Fail(ctx, graph_node, "graph.b", need, "no agent pinned to the leader");
      if (!p.graph.HasSpanningTreeFromLeader())
        Fail(ctx, graph_node, "graph", need, "no spanning tree rooted at the leader");
      break;
  }
  if (ck->check) ck->check(p);
  // What the scenario's Configure refuses, refused here, named after the file.
  try {
    CheckScenarioProblem(p);
  } catch (const InputError& e) {
    throw InputError::At(e.field(), source + ": " + e.what());
  }
  return p;
}

Problem LoadFromText(const std::string& text, const std::vector<std::string>& sets, const std::string& source) {
  ValidationContext ctx;
  ctx.source = source;
  internal::CheckYamlBudget(text, source);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::ParserException& e) {
    const std::string where = source + ":" + std::to_string(e.mark.line + 1);
    throw InputError::At(where, where + ":" + std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError::At(source, source + ": YAML error: " + e.msg);
  }
  if (docs.empty() || (docs.size() == 1 && docs[0].IsNull()))
    throw InputError::At(source,
                         source + ": empty document (expected a problem description, see docs/problem_format.md)");
  if (docs.size() > 1) throw InputError::At(source, source + ": more than one YAML document (one problem per file)");
  YAML::Node root = docs[0];
  if (!root.IsMap()) Fail(ctx, root, "", "expected a mapping (key: value lines)", internal::Describe(root));
  internal::CheckDuplicateKeys(ctx, root, "");

  std::vector<SetOverride> overrides;
  for (const std::string& s : sets) overrides.push_back(ParseSetOverride(s));
  for (const SetOverride& o : overrides) {
    // time.steps and time.horizon_s are alternatives: setting one replaces the other.
    if (o.path == "time.steps" || o.path == "time.horizon_s") {
      YAML::Node time = root["time"];
      if (time.IsMap()) time.remove(o.path == "time.steps" ? "horizon_s" : "steps");
    }
    ApplySet(root, o);
    ctx.set_paths.push_back(o.path);
    ctx.set_texts.push_back(o.text);
  }
  if (!overrides.empty()) {
    const std::string ck = KindOf(root, "controller");
    const Schema schema = ProblemSchema(KindOf(root, "model"), ck);
    for (const SetOverride& o : overrides) CheckSetPath(schema, o, ck);
  }
  return Build(root, ctx, source);
}

}  // namespace

SetOverride ParseSetOverride(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError::At("--set", "--set " + text + ": expected path=value (e.g. design.epsilon=0.5)");
  SetOverride o;
  o.text = text;
  o.path = text.substr(0, eq);
  o.value = text.substr(eq + 1);
  while (!o.path.empty() && o.path.back() == ' ') o.path.pop_back();
  ParsePath(o.path, text);
  return o;
}

Schema ProblemSchema(const std::string& model_kind, const std::string& controller_kind) {
  Schema root("a problem file");
  root.String("name", "scenario name (used for results folders)").Required();
  root.String("description", "one paragraph: what the scenario is, its source and its choices").Default("");
  root.Int("chapter", "thesis chapter (0: not a thesis scenario)").Min(0).Max(7).Default(0);
  root.Map("time", TimeSchema(), "time grid").Required();

  Schema model("agent model kind and the parameters shared by every agent");
  model.String("kind", "agent model kind").Required().Choices(ModelKindNames());
  const ModelKind* mk = FindModelKind(model_kind);
  if (mk != nullptr) model.Merge(OptionalCopy(mk->parameters, true));
  root.Map("model", model, "agent model").Required();

  Schema agent("one agent: initial state and parameters that override model's");
  agent.Vector("x0", mk != nullptr ? mk->state_dim : Dim(), "initial state x_i(0)").Required();
  if (mk != nullptr) agent.Merge(OptionalCopy(mk->parameters, false));
  Field& agents = root.ListOfMaps("agents", agent, "the agents, one entry each (N = number of entries)").Required();
  agents.rows = Dim("N");

  root.Map("graph", GraphSchema(), "communication graph").Required();
  root.Map("leader", LeaderSchema(), "leader signal (required by leader-follower controllers)")
      .DefaultDoc("absent (leaderless)");

  Schema controller("controller kind and its parameters");
  controller.String("kind", "controller kind").Required().Choices(ControllerKindNames());
  const ControllerKind* ck = FindControllerKind(controller_kind);
  Schema design("offline design options of the controller kind");
  if (ck != nullptr) {
    controller.Merge(ck->controller);
    design.Merge(ck->design);
  }
  root.Map("controller", controller, "controller").Required();
  root.Map("design", design, "design options (per controller kind)").DefaultDoc("{} with the kind's defaults");
  root.Map("output", OutputSchema(), "results options").DefaultDoc("{} with the defaults");
  root.ListOfMaps("thesis_claims", ThesisClaimSchema(),
                  "the thesis' printed values this scenario is judged against (thesis_claim.h); the report computes "
                  "each verdict from the run")
      .DefaultDoc("absent (no claims: not a thesis example, or nothing printed to compare)");
  return root;
}

Problem LoadProblemString(const std::string& text, const std::vector<std::string>& sets, const std::string& source) {
  return LoadFromText(text, sets, source);
}

Problem LoadProblemFile(const std::string& path, const std::vector<std::string>& sets) {
  return LoadFromText(io::ReadInputFile(path, "problem file"), sets, path);
}

}  // namespace concord::problems
