#include "concord/problems/scenario_registry.h"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace concord::problems {

namespace {
struct Registry {
  std::map<std::string, ModelKind> models;
  std::map<std::string, ControllerKind> controllers;
  std::map<std::string, Designer> designers;
  std::map<std::string, Simulator> simulators;
  std::map<std::string, std::vector<ReportSectionProvider>> sections;
};
Registry& TheRegistry() {
  static Registry registry;
  return registry;
}
}  // namespace

std::string GraphRequirementText(GraphRequirement r) {
  switch (r) {
    case GraphRequirement::kNone:
      return "any graph";
    case GraphRequirement::kUndirectedConnected:
      return "an undirected connected graph";
    case GraphRequirement::kStronglyConnected:
      return "a strongly connected graph";
    case GraphRequirement::kSpanningTreeFromLeader:
      return "a leader (graph.b) and a spanning tree rooted at the leader";
  }
  return "?";
}

bool RegisterModelKind(ModelKind kind) {
  const std::string name = kind.name;
  if (!TheRegistry().models.emplace(name, std::move(kind)).second)
    throw std::logic_error("model kind registered twice: " + name);
  return true;
}
bool RegisterControllerKind(ControllerKind kind) {
  const std::string name = kind.name;
  if (!TheRegistry().controllers.emplace(name, std::move(kind)).second)
    throw std::logic_error("controller kind registered twice: " + name);
  return true;
}
bool RegisterDesigner(const std::string& controller_kind, Designer designer) {
  if (!TheRegistry().designers.emplace(controller_kind, std::move(designer)).second)
    throw std::logic_error("designer registered twice for " + controller_kind);
  return true;
}
bool RegisterSimulator(const std::string& controller_kind, Simulator simulator) {
  if (!TheRegistry().simulators.emplace(controller_kind, std::move(simulator)).second)
    throw std::logic_error("simulator registered twice for " + controller_kind);
  return true;
}
bool RegisterReportSection(const std::string& controller_kind, ReportSectionProvider provider) {
  TheRegistry().sections[controller_kind].push_back(std::move(provider));
  return true;
}

const ModelKind* FindModelKind(const std::string& name) {
  auto it = TheRegistry().models.find(name);
  return it == TheRegistry().models.end() ? nullptr : &it->second;
}
const ControllerKind* FindControllerKind(const std::string& name) {
  auto it = TheRegistry().controllers.find(name);
  return it == TheRegistry().controllers.end() ? nullptr : &it->second;
}
const Designer* FindDesigner(const std::string& controller_kind) {
  auto it = TheRegistry().designers.find(controller_kind);
  return it == TheRegistry().designers.end() ? nullptr : &it->second;
}
const Simulator* FindSimulator(const std::string& controller_kind) {
  auto it = TheRegistry().simulators.find(controller_kind);
  return it == TheRegistry().simulators.end() ? nullptr : &it->second;
}
std::vector<ReportSectionProvider> FindReportSections(const std::string& controller_kind) {
  auto it = TheRegistry().sections.find(controller_kind);
  if (it == TheRegistry().sections.end()) return {};
  std::vector<ReportSectionProvider> out = it->second;
  std::stable_sort(out.begin(), out.end(),
                   [](const ReportSectionProvider& a, const ReportSectionProvider& b) { return a.title < b.title; });
  return out;
}
std::vector<std::string> ModelKindNames() {
  std::vector<std::string> out;
  for (const auto& [name, kind] : TheRegistry().models) out.push_back(name);
  return out;
}
std::vector<std::string> ControllerKindNames() {
  std::vector<std::string> out;
  for (const auto& [name, kind] : TheRegistry().controllers) out.push_back(name);
  return out;
}

}  // namespace concord::problems
