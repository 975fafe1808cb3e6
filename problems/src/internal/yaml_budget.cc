#include "internal/yaml_budget.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <sstream>
#include <vector>

#include "concord/io/input_error.h"
#include "concord/io/input_file.h"
#include "concord/io/input_limits.h"

namespace concord::problems::internal {
namespace {

// Counts nodes as the validator will see them: an alias counts as the whole
// node it names.
class BudgetHandler final : public YAML::EventHandler {
 public:
  BudgetHandler(std::string source, std::string field) : source_(std::move(source)), field_(std::move(field)) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    Leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const Open_& o : stack_)
      if (o.anchor == anchor) Refuse(mark, "an alias inside the node it names (a node that contains itself)");
    const auto it = sizes_.find(anchor);
    Add(mark, it == sizes_.end() ? 1 : it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Open_ {
    YAML::anchor_t anchor;
    long nodes_before;
  };

  [[noreturn]] void Refuse(const YAML::Mark& mark, const std::string& what) const {
    if (!field_.empty()) throw io::InputError::At(field_, source_ + ": " + what);
    const std::string where = source_ + ":" + std::to_string(mark.line + 1);
    throw io::InputError::At(where, where + ": " + what);
  }
  void Add(const YAML::Mark& mark, long n) {
    nodes_ += n;
    if (nodes_ > io::kMaxYamlNodes)
      Refuse(mark, "more than " + std::to_string(io::kMaxYamlNodes) +
                       " nodes with every alias expanded (the limit io::kMaxYamlNodes)");
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Add(mark, 1);
    if (anchor != YAML::NullAnchor) sizes_[anchor] = 1;
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Add(mark, 1);
    stack_.push_back({anchor, nodes_ - 1});
    if (static_cast<int>(stack_.size()) > io::kMaxNestingDepth)
      Refuse(mark, "lists and maps nested more than " + std::to_string(io::kMaxNestingDepth) +
                       " deep (the limit io::kMaxNestingDepth)");
  }
  void Close() {
    if (stack_.empty()) return;
    const Open_ o = stack_.back();
    stack_.pop_back();
    if (o.anchor != YAML::NullAnchor) sizes_[o.anchor] = nodes_ - o.nodes_before;
  }

  std::string source_, field_;
  long nodes_ = 0;
  std::vector<Open_> stack_;
  std::map<YAML::anchor_t, long> sizes_;
};

}  // namespace

void CheckYamlBudget(const std::string& text, const std::string& source, const std::string& field) {
  io::CheckText(text, source);
  std::istringstream in(text);
  BudgetHandler handler(source, field);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(handler)) {
    }
  } catch (const YAML::Exception&) {
    // Syntax errors are reported by the loader, with its own message.
  }
}

}  // namespace concord::problems::internal
