// Benchmark (not a test): `concord sdp FILE --json` against CSDP 6.2
// (`csdp FILE`, Debian coinor-csdp) on SDPLIB instances, in the same run:
// iterations, whole-process wall time (median of R runs, including file
// reading and process start) and the ratio concord / CSDP.
//
//   bench_sdp_vs_csdp [R=3] [instance ...]
//
// The concord binary is taken from $CONCORD_TOOL, else from the directory of
// this program.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

namespace {

struct Run {
  std::string status = "?";
  int iterations = -1;
  double wall_s = 0.0;
  double objective = NAN;
};

std::string Capture(const std::string& cmd, double& wall_s, int& rc) {
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((cmd + " 2>/dev/null").c_str(), "r"), pclose);
  std::string out;
  if (!pipe) {
    rc = -1;
    return out;
  }
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  rc = pclose(pipe.release());
  wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

Run RunConcord(const std::string& tool, const std::string& file) {
  Run r;
  int rc = 0;
  const std::string out = Capture("'" + tool + "' sdp --json '" + file + "'", r.wall_s, rc);
  try {
    const auto j = nlohmann::json::parse(out);
    r.status = j.at("status").get<std::string>();
    r.iterations = j.at("iterations").get<int>();
    if (j.at("objective").is_number()) r.objective = j.at("objective").get<double>();
  } catch (const std::exception&) {
    r.status = "error(rc=" + std::to_string(rc) + ")";
  }
  return r;
}

Run RunCsdp(const std::string& file) {
  Run r;
  int rc = 0;
  const std::string out = Capture("csdp '" + file + "'", r.wall_s, rc);
  std::smatch m;
  std::string::const_iterator it = out.cbegin();
  const std::regex iter_re("Iter:\\s*(\\d+)");
  while (std::regex_search(it, out.cend(), m, iter_re)) {
    r.iterations = std::stoi(m[1]);
    it = m.suffix().first;
  }
  if (out.find("Success: SDP solved") != std::string::npos) r.status = "solved";
  if (out.find("Partial Success") != std::string::npos) r.status = "partial";
  if (out.find("infeasible") != std::string::npos) r.status = "infeasible";
  // CSDP's primal is SDPA's dual: its "Dual objective value" is cᵀy in SDPA convention.
  const std::regex obj_re("Dual objective value:\\s*([-+0-9.eE]+)");
  if (std::regex_search(out, m, obj_re)) r.objective = std::stod(m[1]);
  return r;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 3;
  std::vector<std::string> names;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (k == 1 && std::all_of(a.begin(), a.end(), ::isdigit)) {
      reps = std::max(1, std::atoi(a.c_str()));
    } else {
      names.push_back(a);
    }
  }
  const std::vector<std::string> tested = {"control1", "control2", "control3", "control4", "truss1", "truss2",
                                           "truss3",   "truss4",   "truss5",   "truss6",   "truss7", "truss8",
                                           "theta1",   "theta2",   "mcp100",   "qap5",     "gpp100", "arch0"};
  if (names.empty()) {
    names = tested;
    for (const char* n : {"control5", "control6", "control7", "theta3"}) names.push_back(n);
  }
  const char* env_tool = std::getenv("CONCORD_TOOL");
  const std::string tool = env_tool ? env_tool : (std::filesystem::path(argv[0]).parent_path() / "concord").string();
  const std::string dir = std::string(CONCORD_DATA_DIR) + "/sdplib/";
  std::printf("concord sdp vs csdp, median wall time of %d run(s) per solver, same machine, same run\n", reps);
  std::printf("%-9s | %-17s %6s %9s %14s | %-8s %6s %9s %14s | %7s\n", "instance", "concord", "iters", "wall_s",
              "objective", "csdp", "iters", "wall_s", "objective", "ratio");
  std::vector<double> ratios_tested, ratios_all;
  for (const std::string& name : names) {
    const std::string file = dir + name + ".dat-s";
    std::vector<double> tc, tk;
    Run c, k;
    for (int r = 0; r < reps; ++r) {
      c = RunConcord(tool, file);
      tc.push_back(c.wall_s);
      k = RunCsdp(file);
      tk.push_back(k.wall_s);
    }
    const double wc = Median(tc), wk = Median(tk);
    const double ratio = wc / wk;
    ratios_all.push_back(ratio);
    if (std::find(tested.begin(), tested.end(), name) != tested.end()) ratios_tested.push_back(ratio);
    std::printf("%-9s | %-17s %6d %9.3f %14.8g | %-8s %6d %9.3f %14.8g | %7.2f\n", name.c_str(), c.status.c_str(),
                c.iterations, wc, c.objective, k.status.c_str(), k.iterations, wk, k.objective, ratio);
    std::fflush(stdout);
  }
  std::printf("median ratio (concord/csdp wall): test-suite instances %.2f, all listed %.2f\n", Median(ratios_tested),
              Median(ratios_all));
  return 0;
}
