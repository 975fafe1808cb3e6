// The repository stands alone: no tracked file refers to a path outside it,
// and every file a comment or document cites by path is inside it.
//
// Checked on every tracked text file (`git ls-files`; without git, every file
// below the source folder but build*/, results/ and .git/):
//   1. a relative path that climbs (`../x`, `../../x`) must, resolved from the
//      citing file's folder, stay inside the repository and exist there;
//   2. a path that starts at a top-level folder of the repository
//      (`docs/thesis_notes.md`, `tests/data/README.md`) must exist;
//   3. a bare Markdown name (`architecture.md`) must be a file of the
//      repository;
//   4. no absolute path into a user's workspace (/work/, /home/, /root/).
// A token that is a pattern rather than a path (it contains or is followed
// by `*`, `<`, `{`, `$`, `%`, `…`) is not a citation and is skipped.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = fs::weakly_canonical(fs::path(CONCORD_SOURCE_DIR));

bool IsPathChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/' || c == '+';
}

bool IsPatternChar(char c) { return c == '*' || c == '<' || c == '{' || c == '$' || c == '%' || c == '['; }

std::vector<std::string> TrackedFiles() {
  std::vector<std::string> files;
  const std::string cmd = "git -C '" + kRoot.string() + "' ls-files -z 2>/dev/null";
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    std::string name;
    int c;
    while ((c = std::fgetc(pipe)) != EOF) {
      if (c == '\0') {
        files.push_back(name);
        name.clear();
      } else {
        name.push_back(static_cast<char>(c));
      }
    }
    pclose(pipe);
  }
  if (!files.empty()) return files;
  for (auto it = fs::recursive_directory_iterator(kRoot); it != fs::recursive_directory_iterator(); ++it) {
    const std::string rel = fs::relative(it->path(), kRoot).string();
    if (it->is_directory() && (rel.rfind("build", 0) == 0 || rel == "results" || rel == ".git")) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) files.push_back(rel);
  }
  return files;
}

bool IsText(const std::string& content) { return content.find('\0') == std::string::npos; }

// Trailing punctuation that ends a sentence, not a path.
std::string TrimToken(std::string token) {
  while (!token.empty() && (token.back() == '.' || token.back() == ',' || token.back() == ':' || token.back() == ';' ||
                            token.back() == ')'))
    token.pop_back();
  return token;
}

bool InsideRoot(const fs::path& p) {
  const fs::path canon = fs::weakly_canonical(p);
  const auto [root_end, unused] = std::mismatch(kRoot.begin(), kRoot.end(), canon.begin(), canon.end());
  (void)unused;
  return root_end == kRoot.end();
}

struct Finding {
  std::string file;
  int line;
  std::string token;
  std::string rule;
};

class Scanner {
 public:
  // `top_folders`: the repository's top-level folders ("design/", …); a path
  // starting with one of them is a citation relative to the repository root.
  Scanner(std::set<std::string> basenames, std::set<std::string> top_folders)
      : basenames_(std::move(basenames)), top_folders_(std::move(top_folders)) {}

  void Scan(const std::string& rel, const std::string& text) {
    const fs::path dir = (kRoot / rel).parent_path();
    int line = 1;
    for (size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        continue;
      }
      const bool starts_token = i == 0 || !IsPathChar(text[i - 1]);
      if (!starts_token) continue;
      size_t end = i;
      while (end < text.size() && IsPathChar(text[end])) ++end;
      if (end == i) {
        // Absolute paths start with '/', which IsPathChar accepts; nothing else to do.
        continue;
      }
      const std::string raw = text.substr(i, end - i);
      const bool pattern = end < text.size() && (IsPatternChar(text[end]) || text.compare(end, 3, "…") == 0);
      Check(rel, line, dir, TrimToken(raw), pattern);
      i = end - 1;
    }
  }

  const std::vector<Finding>& findings() const { return findings_; }

 private:
  void Check(const std::string& rel, int line, const fs::path& dir, const std::string& token, bool pattern) {
    if (token.empty()) return;
    for (const char* prefix : {"/work/", "/home/", "/root/"}) {
      if (token.rfind(prefix, 0) == 0) {
        Add(rel, line, token, "absolute path into a workspace");
        return;
      }
    }
    if (token.rfind("../", 0) == 0) {
      if (pattern) return;
      const fs::path target = dir / token;
      if (!InsideRoot(target)) {
        Add(rel, line, token, "climbs out of the repository");
      } else if (!fs::exists(target)) {
        Add(rel, line, token, "names a file that does not exist");
      }
      return;
    }
    if (pattern) return;
    for (const std::string& top : top_folders_) {
      if (token.rfind(top, 0) == 0 && token.size() > top.size()) {
        if (!ExistsAsCitation(token)) Add(rel, line, token, "names a repository path that does not exist");
        return;
      }
    }
    if (token.find('/') == std::string::npos && token.size() > 3 && token.ends_with(".md") &&
        !basenames_.count(token)) {
      Add(rel, line, token, "names a Markdown file the repository does not have");
    }
  }

  // `design/src/x.cc`; a header by its include path (`online/zbf.h` for
  // online/include/concord/online/zbf.h); a file pair without its ending
  // (`design/src/internal/schur_reorder` for its .h and .cc).
  static bool ExistsAsCitation(const std::string& token) {
    if (fs::exists(kRoot / token)) return true;
    const std::string module = token.substr(0, token.find('/'));
    if (fs::exists(kRoot / module / "include/concord" / token)) return true;
    return fs::exists(kRoot / (token + ".h")) || fs::exists(kRoot / (token + ".cc"));
  }

  void Add(const std::string& rel, int line, const std::string& token, const std::string& rule) {
    findings_.push_back({rel, line, token, rule});
  }

  std::set<std::string> basenames_;
  std::set<std::string> top_folders_;
  std::vector<Finding> findings_;
};

TEST(SelfContained, NoTrackedFileRefersOutsideTheRepository) {
  const std::vector<std::string> files = TrackedFiles();
  ASSERT_GT(files.size(), 100u) << "expected the repository's files under " << kRoot;
  std::set<std::string> basenames;
  // Every top-level folder that holds a tracked file, so a module added later
  // (io/, mat/, python/, …) is checked without a list to keep up to date.
  std::set<std::string> top_folders;
  for (const std::string& f : files) {
    basenames.insert(fs::path(f).filename().string());
    const size_t slash = f.find('/');
    if (slash != std::string::npos && f[0] != '.') top_folders.insert(f.substr(0, slash + 1));
  }
  EXPECT_TRUE(top_folders.count("design/") && top_folders.count("online/")) << "the repository's folders not found";

  Scanner scanner(basenames, top_folders);
  size_t scanned = 0;
  for (const std::string& rel : files) {
    // The copied public suites are third-party data, not citations; this
    // folder's own sources spell the patterns they look for.
    if (rel.rfind("tests/data/", 0) == 0 && !rel.ends_with(".md")) continue;
    if (rel.rfind("tests/repository/", 0) == 0) continue;
    std::ifstream in(kRoot / rel, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    if (!IsText(text)) continue;
    scanner.Scan(rel, text);
    ++scanned;
  }
  EXPECT_GT(scanned, 100u);
  for (const Finding& f : scanner.findings())
    ADD_FAILURE() << f.file << ":" << f.line << ": `" << f.token << "` " << f.rule;
}

TEST(SelfContained, DataDirectoryDefaultsToTheCopyInside) {
  // The default of CONCORD_DATA_DIR is tests/data of this checkout (an
  // override is allowed, so only check when no override was given).
  const fs::path data = fs::weakly_canonical(fs::path(CONCORD_DATA_DIR));
  if (data != fs::weakly_canonical(kRoot / "tests/data")) {
    GTEST_LOG_(INFO) << "CONCORD_DATA_DIR overridden to " << data;
    return;
  }
  for (const char* f :
       {"README.md", "sdplib/optimal_values.tsv", "riccati/reference_solver_runs.tsv", "maros/optimal.tsv"})
    EXPECT_TRUE(fs::exists(data / f)) << (data / f);
}

}  // namespace
