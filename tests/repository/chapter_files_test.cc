// The chapter files hold their configuration, closed loop, metrics and
// figures; what several chapters need lives in one place. So no function
// name is defined (at file scope) in two of problems/src/chapter*.cc.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;

// Names of functions defined at file scope: a line that starts in column 0
// with a return type and a name followed by "(" and whose definition opens
// with "{" (on that line or a later one before any ";").
std::set<std::string> DefinedFunctions(const fs::path& file) {
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::regex def(
      R"(^(?:[A-Za-z_][\w:<>,\s\*&]*?[\s\*&]+)([A-Za-z_]\w*)\s*\([^;{]*\)\s*(?:const\s*)?(?:override\s*)?\{)",
      std::regex::multiline);
  std::set<std::string> names;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), def); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    if (name == "if" || name == "for" || name == "while" || name == "switch") continue;
    names.insert(name);
  }
  return names;
}

TEST(ChapterFiles, NoFunctionIsDefinedInTwoChapterFiles) {
  const fs::path dir = fs::path(CONCORD_SOURCE_DIR) / "problems" / "src";
  std::map<std::string, std::string> where;
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("chapter", 0) != 0 || e.path().extension() != ".cc") continue;
    ++files;
    for (const std::string& f : DefinedFunctions(e.path())) {
      const auto [it, fresh] = where.emplace(f, name);
      EXPECT_TRUE(fresh) << f << " is defined in " << it->second << " and in " << name;
    }
  }
  EXPECT_GE(files, 7);  // chapter2–6 scenarios and the two designers
  EXPECT_GT(where.size(), 30u) << "the scanner found too few definitions to be trusted";
}

}  // namespace
