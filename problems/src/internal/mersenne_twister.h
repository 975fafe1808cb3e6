#pragma once
// MT19937 (Matsumoto and Nishimura 1998) seeded as Python's random.Random(n)
// seeds it (init_by_array with the 32-bit words of n), and Python's
// random() (53-bit doubles from two outputs) and uniform(a, b). The scene
// generators use it so that a seeded scene is the same on every platform —
// and the same as problems/data/generate_ch6_scenarios.py made the shipped
// ones (tests/problems/scene_generator_test.cc checks that).

#include <array>
#include <cstdint>

namespace concord::problems::internal {

class MersenneTwister {
 public:
  explicit MersenneTwister(std::uint64_t seed);
  std::uint32_t Next();  // genrand_int32
  double Random();       // [0, 1) with 53 random bits, as Python's random.random()
  double Uniform(double a, double b) { return a + (b - a) * Random(); }

 private:
  void InitGenrand(std::uint32_t s);
  std::array<std::uint32_t, 624> mt_{};
  int index_ = 625;
};

}  // namespace concord::problems::internal
