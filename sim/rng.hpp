// The simulator's deterministic random numbers. std::mt19937_64's sequence is
// fixed by the C++ standard; the normal deviates use our own Marsaglia polar
// transform (std::normal_distribution is implementation-defined), so a seed
// gives the same numbers with any standard library.
#pragma once

#include <cstdint>
#include <random>

namespace gpsatt::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform on (0, 1), 53 random bits, never 0 or 1.
  double uniform();

  // Standard normal deviate.
  double normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// A well-mixed derived seed (splitmix64 finaliser), for independent streams.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace gpsatt::sim
