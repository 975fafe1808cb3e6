#include "concord/problems/sweep_export.h"

#include <cstdio>
#include <sstream>

#include "concord/io/atomic_file.h"
#include "concord/io/output_folder.h"

namespace concord::problems {
namespace {

std::string ShellQuote(const std::string& s) {
  if (s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./=:-+[],") ==
      std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

ExportedCase ExportCase(const SweepManifest& m, const SweepCase& c, const std::filesystem::path& dir,
                        const std::string& subfolder, const std::string& tool) {
  const CaseProblem p = MakeCaseProblem(m, c);
  const SweepSource& source = m.sources[c.source];
  char stem[32];
  std::snprintf(stem, sizeof stem, "case_%06ld", c.id);
  const std::string extension = source.generator.empty() ? source.file.extension().string() : ".json";
  io::CreateOutputFolder(dir / subfolder, "export folder");
  ExportedCase e;
  e.problem_file = subfolder + "/" + stem + extension;
  io::WriteFileAtomically(dir / e.problem_file, p.text);
  e.command = tool + " simulate " + ShellQuote(e.problem_file);
  for (const std::string& s : p.sets) e.command += " --set " + ShellQuote(s);
  if (!m.gains.empty()) e.command += " --gains " + ShellQuote(std::filesystem::absolute(m.gains).string());
  e.command += " --out runs/" + std::string(stem);
  return e;
}

long ExportSweepCases(const SweepManifest& m, const std::filesystem::path& dir, const std::string& tool) {
  std::ostringstream commands;
  const long n = CaseCount(m);
  for (long id = 1; id <= n; ++id) {
    const ExportedCase e = ExportCase(m, CaseById(m, id), dir, "problems", tool);
    char stem[32];
    std::snprintf(stem, sizeof stem, "case_%06ld", id);
    commands << e.command << " --json > runs/" << stem << ".json\n";
  }
  io::WriteFileAtomically(dir / "commands.txt", commands.str());
  io::CreateOutputFolder(dir / "runs", "export folder");
  return n;
}

}  // namespace concord::problems
