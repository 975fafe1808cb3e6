#include "support/mmqp_reader.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "support/checkers.h"

namespace concord::testing {
namespace {

double ParseValue(const std::string& t) {
  if (t == "inf" || t == "+inf") return std::numeric_limits<double>::infinity();
  if (t == "-inf") return -std::numeric_limits<double>::infinity();
  return std::stod(t);
}

}  // namespace

online::SparseQpProblem ReadMmqp(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line, key;
  int n = 0, m = 0;
  online::SparseQpProblem p;
  std::vector<Eigen::Triplet<double>> tp, ta;
  auto next = [&](std::istringstream& ss) {
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      ss = std::istringstream(line);
      return true;
    }
    return false;
  };
  std::istringstream ss;
  while (next(ss)) {
    ss >> key;
    int k = 0;
    if (key == "n") {
      ss >> n;
    } else if (key == "m") {
      ss >> m;
    } else if (key == "r") {
      std::string v;
      ss >> v;
      p.r = ParseValue(v);
    } else if (key == "P" || key == "A") {
      ss >> k;
      for (int e = 0; e < k; ++e) {
        next(ss);
        int i, j;
        std::string v;
        ss >> i >> j >> v;
        (key == "P" ? tp : ta).emplace_back(i, j, ParseValue(v));
      }
    } else if (key == "q" || key == "l" || key == "u") {
      ss >> k;
      Eigen::VectorXd v(k);
      for (int e = 0; e < k; ++e) {
        next(ss);
        std::string t;
        ss >> t;
        v[e] = ParseValue(t);
      }
      (key == "q" ? p.q : key == "l" ? p.l : p.u) = v;
    }
  }
  p.P.resize(n, n);
  p.P.setFromTriplets(tp.begin(), tp.end());
  p.A.resize(m, n);
  p.A.setFromTriplets(ta.begin(), ta.end());
  return p;
}

std::map<std::string, double> ReadMarosOptimal() {
  std::ifstream in(DataPath("maros/optimal.tsv"));
  std::string line;
  std::getline(in, line);  // header
  std::map<std::string, double> opt;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string name;
    double n, m, nnzp, nnza, neq, obj;
    ss >> name >> n >> m >> nnzp >> nnza >> neq >> obj;
    opt[name] = obj;
  }
  return opt;
}

}  // namespace concord::testing
