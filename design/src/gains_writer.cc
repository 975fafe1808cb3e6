#include "concord/design/gains_writer.h"

#include <chrono>
#include <ctime>
#include <fstream>
#include <stdexcept>

#include "concord/gains/gains_file.h"
#include "concord/io/atomic_file.h"

#ifndef CONCORD_VERSION
#define CONCORD_VERSION "unknown"
#endif

namespace concord::design {
namespace {

// Complete or absent: a temporary file, then rename (io/atomic_file.h).
void WriteText(const std::string& path, const std::string& text) { io::WriteFileAtomically(path, text); }

}  // namespace

gains::Provenance MakeProvenance(const std::string& problem, const std::string& problem_source) {
  gains::Provenance p;
  p.problem = problem;
  p.problem_source = problem_source;
  p.concord_version = CONCORD_VERSION;
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  p.created_utc = buf;
  return p;
}

void WriteGainsFile(const std::string& path, const gains::IsmcGains& g) { WriteText(path, gains::FormatGains(g)); }

void WriteGainsFile(const std::string& path, const gains::LqrConsensusGains& g) {
  WriteText(path, gains::FormatGains(g));
}

}  // namespace concord::design
