#include "concord/problems/sweep_manifest.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "concord/problems/input_error.h"
#include "concord/problems/problem_loader.h"
#include "concord/problems/scene_generator.h"
#include "internal/yaml_validator.h"

namespace concord::problems {
namespace {

using internal::Child;
using internal::Describe;
using internal::Fail;
using internal::ValidationContext;
using ordered = nlohmann::ordered_json;

constexpr long kMaxCases = 10'000'000;
constexpr long kMaxAxisValues = 100'000;

// The whole node as YAML flow text (for `--set` values), untruncated.
std::string FlowText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << node;
  return e.c_str();
}

// FNV-1a, 64 bits: a stable fingerprint of a scenario or gains file.
std::string Fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool ParseSeed(const std::string& s, std::uint64_t* out) {
  if (s.empty() || s.size() > 19) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  *out = std::stoull(s);
  return true;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// ---- the generators' fields ------------------------------------------------

enum class FieldType { kInt, kDouble, kBool, kString };

struct GeneratorField {
  FieldType type;
  std::function<void(void* spec, const std::string& value)> set;
};

struct Generator {
  std::map<std::string, GeneratorField> fields;
  std::function<std::string(const ordered& spec, std::uint64_t seed, bool seeded)> make;
};

template <class Spec>
GeneratorField Int(int Spec::*member) {
  return {FieldType::kInt, [member](void* s, const std::string& v) { static_cast<Spec*>(s)->*member = std::stoi(v); }};
}
template <class Spec>
GeneratorField Real(double Spec::*member) {
  return {FieldType::kDouble,
          [member](void* s, const std::string& v) { static_cast<Spec*>(s)->*member = std::stod(v); }};
}
template <class Spec>
GeneratorField Text(std::string Spec::*member) {
  return {FieldType::kString, [member](void* s, const std::string& v) { static_cast<Spec*>(s)->*member = v; }};
}
template <class Spec>
GeneratorField Flag(bool Spec::*member) {
  return {FieldType::kBool,
          [member](void* s, const std::string& v) { static_cast<Spec*>(s)->*member = (v == "true"); }};
}

template <class Spec>
std::function<std::string(const ordered&, std::uint64_t, bool)> Maker(
    const std::map<std::string, GeneratorField>* fields, std::string (*scene)(const Spec&, const std::string&)) {
  return [fields, scene](const ordered& values, std::uint64_t seed, bool seeded) {
    Spec spec;
    for (const auto& [name, value] : values.items()) fields->at(name).set(&spec, value.template get<std::string>());
    if (seeded) spec.seed = seed;
    return scene(spec, "");
  };
}

const std::map<std::string, Generator>& Generators() {
  static const std::map<std::string, Generator> generators = [] {
    std::map<std::string, Generator> g;
    {
      Generator& s = g["ch6_swap"];
      using S = SwapSceneSpec;
      s.fields = {{"agents", Int(&S::agents)},
                  {"radius_m", Real(&S::radius_m)},
                  {"jitter_slots", Real(&S::jitter_slots)},
                  {"horizon_s", Real(&S::horizon_s)},
                  {"gamma", Real(&S::gamma)}};
      s.make = Maker<S>(&s.fields, &SwapScene);
    }
    {
      Generator& s = g["ch6_crowd"];
      using S = CrowdSceneSpec;
      s.fields = {{"agents", Int(&S::agents)},
                  {"half_width_m", Real(&S::half_width_m)},
                  {"min_separation_m", Real(&S::min_separation_m)},
                  {"horizon_s", Real(&S::horizon_s)},
                  {"gamma", Real(&S::gamma)}};
      s.make = Maker<S>(&s.fields, &CrowdScene);
    }
    {
      Generator& s = g["ch6_random"];
      using S = RandomSceneSpec;
      s.fields = {{"min_agents", Int(&S::min_agents)},
                  {"max_agents", Int(&S::max_agents)},
                  {"log_uniform_agents", Flag(&S::log_uniform_agents)},
                  {"area_per_agent_m2", Real(&S::area_per_agent_m2)},
                  {"min_separation_m", Real(&S::min_separation_m)},
                  {"goal_range_m", Real(&S::goal_range_m)},
                  {"max_obstacles", Int(&S::max_obstacles)},
                  {"obstacle_radius_min_m", Real(&S::obstacle_radius_min_m)},
                  {"obstacle_radius_max_m", Real(&S::obstacle_radius_max_m)},
                  {"obstacle_clearance_m", Real(&S::obstacle_clearance_m)},
                  {"speed_min", Real(&S::speed_min)},
                  {"speed_max", Real(&S::speed_max)},
                  {"max_acceleration", Real(&S::max_acceleration)},
                  {"horizon_s", Real(&S::horizon_s)},
                  {"gamma", Real(&S::gamma)},
                  {"qp", Text(&S::qp)}};
      s.make = Maker<S>(&s.fields, &RandomScene);
    }
    return g;
  }();
  return generators;
}

std::string Known(const std::map<std::string, GeneratorField>& fields) {
  std::string s;
  for (const auto& [name, f] : fields) s += (s.empty() ? "" : ", ") + name;
  return s;
}

// A generator field's value as text the field accepts, or a failure.
std::string CheckedGeneratorValue(const ValidationContext& ctx, const YAML::Node& node, const std::string& path,
                                  const GeneratorField& field) {
  if (!node.IsScalar()) Fail(ctx, node, path, "expected a single value", Describe(node));
  const std::string v = node.Scalar();
  double d = 0;
  switch (field.type) {
    case FieldType::kInt:
      if (!ParseDouble(v, &d) || d != std::floor(d) || std::abs(d) > 1e9)
        Fail(ctx, node, path, "expected an integer", Describe(node));
      return std::to_string(static_cast<long>(d));
    case FieldType::kDouble:
      if (!ParseDouble(v, &d)) Fail(ctx, node, path, "expected a finite number", Describe(node));
      return v;
    case FieldType::kBool:
      if (v != "true" && v != "false") Fail(ctx, node, path, "expected true or false", Describe(node));
      return v;
    case FieldType::kString:
      return v;
  }
  return v;
}

// ---- the manifest ------------------------------------------------------------

const std::set<std::string> kTopKeys = {"name", "description", "scenarios", "generator", "seeds", "seed_path",
                                        "grid", "set",         "gains",     "metrics",   "plots", "worst"};

std::string KeyList(const std::set<std::string>& keys) {
  std::string s;
  for (const std::string& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

void CheckKeys(const ValidationContext& ctx, const YAML::Node& map, const std::string& path,
               const std::set<std::string>& known) {
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (!known.count(key))
      Fail(ctx, kv.first, path.empty() ? key : path + "." + key, "unknown field (known: " + KeyList(known) + ")");
  }
}

std::vector<std::string> AxisValues(const ValidationContext& ctx, const YAML::Node& node, const std::string& path) {
  std::vector<std::string> values;
  if (node.IsSequence()) {
    if (node.size() == 0) Fail(ctx, node, path, "empty grid: give at least one value");
    if (static_cast<long>(node.size()) > kMaxAxisValues)
      Fail(ctx, node, path, "at most " + std::to_string(kMaxAxisValues) + " values per axis");
    for (const auto& v : node) {
      if (v.IsNull()) Fail(ctx, v, path, "a grid value cannot be null");
      values.push_back(FlowText(v));
    }
    return values;
  }
  if (node.IsMap()) {
    CheckKeys(ctx, node, path, {"from", "to", "step"});
    double lo = 0, hi = 0, step = 0;
    for (const char* k : {"from", "to", "step"})
      if (!Child(node, k).IsDefined()) Fail(ctx, node, path + "." + k, "required in a range {from, to, step}");
    if (!Child(node, "from").IsScalar() || !ParseDouble(Child(node, "from").Scalar(), &lo))
      Fail(ctx, Child(node, "from"), path + ".from", "expected a finite number", Describe(Child(node, "from")));
    if (!Child(node, "to").IsScalar() || !ParseDouble(Child(node, "to").Scalar(), &hi))
      Fail(ctx, Child(node, "to"), path + ".to", "expected a finite number", Describe(Child(node, "to")));
    if (!Child(node, "step").IsScalar() || !ParseDouble(Child(node, "step").Scalar(), &step) || !(step > 0))
      Fail(ctx, Child(node, "step"), path + ".step", "expected a positive number", Describe(Child(node, "step")));
    if (hi < lo) Fail(ctx, node, path, "empty grid: to < from", FlowText(node));
    const double count = std::floor((hi - lo) / step * (1 + 1e-12) + 1e-9) + 1;
    if (count > kMaxAxisValues)
      Fail(ctx, node, path, "at most " + std::to_string(kMaxAxisValues) + " values per axis",
           std::to_string(static_cast<long>(count)) + " values");
    for (long k = 0; k < static_cast<long>(count); ++k) {
      // 12 significant digits: 0.1 + 2·0.1 is written 0.3.
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.12g", lo + k * step);
      values.push_back(buf);
    }
    return values;
  }
  Fail(ctx, node, path, "expected a list of values or a range {from, to, step}", Describe(node));
}

std::vector<std::uint64_t> Seeds(const ValidationContext& ctx, const YAML::Node& node) {
  std::vector<std::uint64_t> seeds;
  auto seed = [&](const YAML::Node& n, const std::string& path) {
    std::uint64_t s = 0;
    if (!n.IsScalar() || !ParseSeed(n.Scalar(), &s))
      Fail(ctx, n, path, "expected a non-negative integer seed", Describe(n));
    return s;
  };
  if (node.IsSequence()) {
    if (node.size() == 0) Fail(ctx, node, "seeds", "empty: give at least one seed");
    for (size_t i = 0; i < node.size(); ++i) seeds.push_back(seed(node[i], "seeds[" + std::to_string(i) + "]"));
  } else if (node.IsMap()) {
    CheckKeys(ctx, node, "seeds", {"first", "count"});
    for (const char* k : {"first", "count"})
      if (!Child(node, k).IsDefined()) Fail(ctx, node, std::string("seeds.") + k, "required in {first, count}");
    const std::uint64_t first = seed(Child(node, "first"), "seeds.first");
    const std::uint64_t count = seed(Child(node, "count"), "seeds.count");
    if (count == 0 || count > static_cast<std::uint64_t>(kMaxAxisValues))
      Fail(ctx, Child(node, "count"), "seeds.count", "expected 1 … " + std::to_string(kMaxAxisValues),
           std::to_string(count));
    for (std::uint64_t k = 0; k < count; ++k) seeds.push_back(first + k);
  } else {
    Fail(ctx, node, "seeds", "expected a list of seeds or {first, count}", Describe(node));
  }
  std::set<std::uint64_t> seen;
  for (size_t i = 0; i < seeds.size(); ++i)
    if (!seen.insert(seeds[i]).second)
      Fail(ctx, node, "seeds[" + std::to_string(i) + "]", "repeated seed", std::to_string(seeds[i]));
  return seeds;
}

std::vector<std::string> StringList(const ValidationContext& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() == 0)
    Fail(ctx, node, path, "expected a non-empty list of names", Describe(node));
  std::vector<std::string> out;
  for (size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar() || node[i].Scalar().empty())
      Fail(ctx, node[i], path + "[" + std::to_string(i) + "]", "expected a name", Describe(node[i]));
    out.push_back(node[i].Scalar());
  }
  return out;
}

std::string Set(const std::string& path, const std::string& value) { return path + "=" + value; }

const std::string kGeneratorPrefix = "generator.";

bool IsGeneratorPath(const std::string& path) { return path.rfind(kGeneratorPrefix, 0) == 0; }

// The problem text and sets of (source, seed, grid values), without validation.
CaseProblem Compose(const SweepManifest& m, int source, const std::uint64_t* seed,
                    const std::vector<std::pair<std::string, std::string>>& values) {
  const SweepSource& s = m.sources[source];
  CaseProblem p;
  p.sets = m.sets;
  if (s.generator.empty()) {
    p.text = s.text;
    p.source_name = s.file.string();
    if (seed && !m.seed_path.empty()) p.sets.push_back(Set(m.seed_path, std::to_string(*seed)));
    for (const auto& [path, value] : values) p.sets.push_back(Set(path, value));
  } else {
    ordered spec = s.spec;
    for (const auto& [path, value] : values) {
      if (IsGeneratorPath(path))
        spec[path.substr(kGeneratorPrefix.size())] = value;
      else
        p.sets.push_back(Set(path, value));
    }
    p.source_name = s.label + (seed ? " seed " + std::to_string(*seed) : "");
    try {
      p.text = Generators().at(s.generator).make(spec, seed ? *seed : 0, seed != nullptr);
    } catch (const std::invalid_argument& e) {
      throw InputError(p.source_name + ": " + e.what());
    }
  }
  return p;
}

}  // namespace

SweepManifest LoadSweepManifest(const std::string& path) {
  SweepManifest m;
  m.file = path;
  ValidationContext ctx;
  ctx.source = path;
  const std::string text = ReadFile(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": YAML error: " + e.msg);
  }
  if (!root.IsMap())
    Fail(ctx, root, "", "expected a sweep manifest (a mapping, see docs/sweep_format.md)", Describe(root));
  internal::CheckDuplicateKeys(ctx, root, "");
  CheckKeys(ctx, root, "", kTopKeys);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();

  const YAML::Node name = Child(root, "name");
  if (!name.IsDefined() || !name.IsScalar() || name.Scalar().empty())
    Fail(ctx, name.IsDefined() ? name : root, "name", "required: the sweep's name", Describe(name));
  m.name = name.Scalar();

  // Sources.
  const YAML::Node scenarios = Child(root, "scenarios");
  const YAML::Node generator = Child(root, "generator");
  if (scenarios.IsDefined() == generator.IsDefined())
    Fail(ctx, root, "scenarios", "give exactly one of scenarios (a list of problem files) or generator");
  if (scenarios.IsDefined()) {
    const std::vector<std::string> files = StringList(ctx, scenarios, "scenarios");
    for (size_t i = 0; i < files.size(); ++i) {
      SweepSource s;
      s.label = files[i];
      s.file = std::filesystem::path(files[i]).is_absolute() ? std::filesystem::path(files[i]) : dir / files[i];
      std::ifstream in(s.file, std::ios::binary);
      if (!in) Fail(ctx, scenarios[i], "scenarios[" + std::to_string(i) + "]", "cannot read the file", s.file.string());
      std::ostringstream t;
      t << in.rdbuf();
      s.text = t.str();
      m.sources.push_back(std::move(s));
    }
  } else {
    if (!generator.IsMap()) Fail(ctx, generator, "generator", "expected {kind: …, fields…}", Describe(generator));
    const YAML::Node kind = Child(generator, "kind");
    std::string kinds;
    for (const auto& [k, g] : Generators()) kinds += (kinds.empty() ? "" : ", ") + k;
    if (!kind.IsDefined() || !kind.IsScalar() || !Generators().count(kind.Scalar()))
      Fail(ctx, kind.IsDefined() ? kind : generator, "generator.kind", "expected one of " + kinds, Describe(kind));
    SweepSource s;
    s.generator = kind.Scalar();
    s.label = "generator:" + s.generator;
    s.spec = ordered::object();
    const Generator& g = Generators().at(s.generator);
    for (const auto& kv : generator) {
      const std::string key = kv.first.Scalar();
      if (key == "kind") continue;
      if (key == "seed") Fail(ctx, kv.first, "generator.seed", "the seeds come from the manifest's seeds field");
      const auto f = g.fields.find(key);
      if (f == g.fields.end())
        Fail(ctx, kv.first, "generator." + key,
             "unknown field of " + s.generator + " (known: " + Known(g.fields) + ")");
      s.spec[key] = CheckedGeneratorValue(ctx, kv.second, "generator." + key, f->second);
    }
    m.sources.push_back(std::move(s));
  }

  // Seeds.
  const YAML::Node seeds = Child(root, "seeds");
  if (seeds.IsDefined()) m.seeds = Seeds(ctx, seeds);
  const YAML::Node seed_path = Child(root, "seed_path");
  if (seed_path.IsDefined()) {
    if (!seed_path.IsScalar() || seed_path.Scalar().empty())
      Fail(ctx, seed_path, "seed_path", "expected a --set path (e.g. graph.seed)", Describe(seed_path));
    if (!generator.IsDefined() && !seeds.IsDefined()) Fail(ctx, seed_path, "seed_path", "needs seeds");
    if (generator.IsDefined())
      Fail(ctx, seed_path, "seed_path", "only for scenario files (a generator takes the seed itself)");
    m.seed_path = seed_path.Scalar();
  }
  if (seeds.IsDefined() && scenarios.IsDefined() && m.seed_path.empty())
    Fail(ctx, seeds, "seed_path", "required with seeds and scenario files: the --set path that takes the seed");

  // Fixed overrides.
  const YAML::Node set = Child(root, "set");
  if (set.IsDefined()) {
    if (!set.IsMap()) Fail(ctx, set, "set", "expected a mapping of --set paths to values", Describe(set));
    for (const auto& kv : set) {
      const std::string p = kv.first.Scalar();
      if (IsGeneratorPath(p)) Fail(ctx, kv.first, "set." + p, "set generator fields under generator:");
      m.sets.push_back(Set(p, FlowText(kv.second)));
    }
  }

  // Grid.
  const YAML::Node grid = Child(root, "grid");
  if (grid.IsDefined()) {
    if (!grid.IsMap() || grid.size() == 0)
      Fail(ctx, grid, "grid", "expected a mapping of --set paths to lists or ranges", Describe(grid));
    for (const auto& kv : grid) {
      SweepParameter p;
      p.path = kv.first.Scalar();
      p.values = AxisValues(ctx, kv.second, "grid." + p.path);
      if (IsGeneratorPath(p.path)) {
        if (!generator.IsDefined()) Fail(ctx, kv.first, "grid." + p.path, "no generator in this manifest");
        const Generator& g = Generators().at(m.sources[0].generator);
        const std::string field = p.path.substr(kGeneratorPrefix.size());
        const auto f = g.fields.find(field);
        if (f == g.fields.end())
          Fail(ctx, kv.first, "grid." + p.path,
               "unknown field of " + m.sources[0].generator + " (known: " + Known(g.fields) + ")");
        const YAML::Node values = kv.second.IsSequence() ? kv.second : YAML::Node();
        for (size_t i = 0; i < p.values.size(); ++i) {
          const YAML::Node v = values.IsDefined() ? values[i] : YAML::Node(p.values[i]);
          p.values[i] = CheckedGeneratorValue(ctx, v, "grid." + p.path + "[" + std::to_string(i) + "]", f->second);
        }
      }
      for (const SweepParameter& q : m.grid)
        if (q.path == p.path) Fail(ctx, kv.first, "grid." + p.path, "repeated path");
      m.grid.push_back(std::move(p));
    }
  }

  // Gains.
  const YAML::Node gains = Child(root, "gains");
  if (gains.IsDefined()) {
    if (!gains.IsScalar() || gains.Scalar().empty())
      Fail(ctx, gains, "gains", "expected a gains file", Describe(gains));
    m.gains = std::filesystem::path(gains.Scalar()).is_absolute() ? std::filesystem::path(gains.Scalar())
                                                                  : dir / gains.Scalar();
    if (!std::ifstream(m.gains)) Fail(ctx, gains, "gains", "cannot read the file", m.gains.string());
  }

  // Metrics, plots, worst cases.
  const YAML::Node metrics = Child(root, "metrics");
  if (!metrics.IsDefined()) Fail(ctx, root, "metrics", "required: the summary keys to collect (e.g. [min_barrier])");
  m.metrics = StringList(ctx, metrics, "metrics");
  std::set<std::string> columns = {"seed", "case"};
  for (const std::string& k : m.metrics) columns.insert(k);
  for (const SweepParameter& p : m.grid) columns.insert(p.path);
  const YAML::Node plots = Child(root, "plots");
  if (plots.IsDefined()) {
    if (!plots.IsSequence()) Fail(ctx, plots, "plots", "expected a list of {x, y[, log_x]}", Describe(plots));
    for (size_t i = 0; i < plots.size(); ++i) {
      const std::string at = "plots[" + std::to_string(i) + "]";
      const YAML::Node p = plots[i];
      if (!p.IsMap()) Fail(ctx, p, at, "expected {x, y[, log_x]}", Describe(p));
      CheckKeys(ctx, p, at, {"x", "y", "log_x"});
      SweepPlot plot;
      for (const char* axis : {"x", "y"}) {
        const YAML::Node a = Child(p, axis);
        if (!a.IsDefined() || !a.IsScalar() || !columns.count(a.Scalar()))
          Fail(ctx, a.IsDefined() ? a : p, at + "." + axis,
               "expected a grid path, a metric, seed or case (known: " + KeyList(columns) + ")", Describe(a));
        (std::string(axis) == "x" ? plot.x : plot.y) = a.Scalar();
      }
      const YAML::Node log_x = Child(p, "log_x");
      if (log_x.IsDefined()) {
        if (!log_x.IsScalar() || (log_x.Scalar() != "true" && log_x.Scalar() != "false"))
          Fail(ctx, log_x, at + ".log_x", "expected true or false", Describe(log_x));
        plot.log_x = log_x.Scalar() == "true";
      }
      m.plots.push_back(plot);
    }
  }
  const YAML::Node worst = Child(root, "worst");
  if (worst.IsDefined()) {
    if (!worst.IsMap()) Fail(ctx, worst, "worst", "expected {metric, order, count}", Describe(worst));
    CheckKeys(ctx, worst, "worst", {"metric", "order", "count"});
    SweepWorst w;
    const YAML::Node metric = Child(worst, "metric");
    if (!metric.IsDefined() || !metric.IsScalar() ||
        std::find(m.metrics.begin(), m.metrics.end(), metric.Scalar()) == m.metrics.end())
      Fail(ctx, metric.IsDefined() ? metric : worst, "worst.metric", "expected one of the metrics", Describe(metric));
    w.metric = metric.Scalar();
    const YAML::Node order = Child(worst, "order");
    if (order.IsDefined()) {
      if (!order.IsScalar() || (order.Scalar() != "ascending" && order.Scalar() != "descending"))
        Fail(ctx, order, "worst.order", "expected ascending (smallest first) or descending", Describe(order));
      w.ascending = order.Scalar() == "ascending";
    }
    const YAML::Node count = Child(worst, "count");
    if (count.IsDefined()) {
      double c = 0;
      if (!count.IsScalar() || !ParseDouble(count.Scalar(), &c) || c != std::floor(c) || c < 1 || c > 1000)
        Fail(ctx, count, "worst.count", "expected an integer 1 … 1000", Describe(count));
      w.count = static_cast<int>(c);
    }
    m.worst = w;
  }

  // Size.
  double cases = static_cast<double>(m.sources.size()) * std::max<size_t>(1, m.seeds.size());
  for (const SweepParameter& p : m.grid) cases *= static_cast<double>(p.values.size());
  if (cases > kMaxCases)
    Fail(ctx, root, "grid", "at most " + std::to_string(kMaxCases) + " cases", std::to_string(cases) + " cases");

  // Every path and value against the problem schema: each source with the
  // fixed sets and the first seed, then each grid value alone.
  const std::uint64_t* first_seed = m.seeds.empty() ? nullptr : &m.seeds.front();
  for (size_t s = 0; s < m.sources.size(); ++s) {
    const std::string where = scenarios.IsDefined() ? "scenarios[" + std::to_string(s) + "]" : "generator";
    const YAML::Node node = scenarios.IsDefined() ? scenarios[s] : generator;
    // Each fixed set alone, then all of them.
    SweepManifest one = m;
    for (size_t k = 0; k < m.sets.size(); ++k) {
      one.sets = {m.sets[k]};
      const std::string key = m.sets[k].substr(0, m.sets[k].find('='));
      try {
        const CaseProblem p = Compose(one, static_cast<int>(s), first_seed, {});
        LoadProblemString(p.text, p.sets, p.source_name);
      } catch (const std::invalid_argument& e) {
        Fail(ctx, Child(set, key), "set." + key, e.what());
      }
    }
    try {
      const CaseProblem p = Compose(m, static_cast<int>(s), first_seed, {});
      LoadProblemString(p.text, p.sets, p.source_name);
    } catch (const std::invalid_argument& e) {
      Fail(ctx, node, where, e.what());
    }
    for (const SweepParameter& axis : m.grid) {
      for (size_t i = 0; i < axis.values.size(); ++i) {
        try {
          const CaseProblem p = Compose(m, static_cast<int>(s), first_seed, {{axis.path, axis.values[i]}});
          LoadProblemString(p.text, p.sets, p.source_name);
        } catch (const std::invalid_argument& e) {
          Fail(ctx, Child(grid, axis.path), "grid." + axis.path + "[" + std::to_string(i) + "]", e.what());
        }
      }
    }
  }

  // The definition (what a resumed or merged run must share).
  ordered sources = ordered::array();
  for (const SweepSource& s : m.sources) {
    ordered o = {{"label", s.label}};
    if (s.generator.empty())
      o["fingerprint"] = Fingerprint(s.text);
    else
      o["spec"] = s.spec;
    sources.push_back(o);
  }
  ordered grid_def = ordered::array();
  for (const SweepParameter& p : m.grid) grid_def.push_back({{"path", p.path}, {"values", p.values}});
  m.definition = {{"name", m.name},
                  {"sources", sources},
                  {"seeds", m.seeds},
                  {"seed_path", m.seed_path},
                  {"grid", grid_def},
                  {"set", m.sets},
                  {"gains", m.gains.empty() ? ordered(nullptr) : ordered(Fingerprint(ReadFile(m.gains)))}};
  return m;
}

long CaseCount(const SweepManifest& m) {
  long n = static_cast<long>(m.sources.size()) * static_cast<long>(std::max<size_t>(1, m.seeds.size()));
  for (const SweepParameter& p : m.grid) n *= static_cast<long>(p.values.size());
  return n;
}

SweepCase CaseById(const SweepManifest& m, long id) {
  if (id < 1 || id > CaseCount(m))
    throw std::out_of_range("case " + std::to_string(id) + " is not in 1 … " + std::to_string(CaseCount(m)));
  SweepCase c;
  c.id = id;
  long rest = id - 1;
  c.value_index.assign(m.grid.size(), 0);
  for (size_t k = m.grid.size(); k-- > 0;) {
    const long n = static_cast<long>(m.grid[k].values.size());
    c.value_index[k] = static_cast<int>(rest % n);
    rest /= n;
  }
  if (!m.seeds.empty()) {
    const long n = static_cast<long>(m.seeds.size());
    c.seed = m.seeds[rest % n];
    rest /= n;
  }
  c.source = static_cast<int>(rest);
  return c;
}

CaseProblem MakeCaseProblem(const SweepManifest& m, const SweepCase& c) {
  std::vector<std::pair<std::string, std::string>> values;
  for (size_t k = 0; k < m.grid.size(); ++k) values.emplace_back(m.grid[k].path, m.grid[k].values[c.value_index[k]]);
  return Compose(m, c.source, c.seed ? &*c.seed : nullptr, values);
}

nlohmann::ordered_json CaseKey(const SweepManifest& m, const SweepCase& c) {
  ordered parameters = ordered::object();
  for (size_t k = 0; k < m.grid.size(); ++k) parameters[m.grid[k].path] = m.grid[k].values[c.value_index[k]];
  return {{"case", c.id},
          {"source", m.sources[c.source].label},
          {"seed", c.seed ? ordered(*c.seed) : ordered(nullptr)},
          {"parameters", parameters}};
}

}  // namespace concord::problems
