#pragma once
// Seeds and random draws of a Monte Carlo campaign (issue 7), portable across standard libraries:
// std::normal_distribution and std::uniform_real_distribution are implementation-defined, so the draws
// are made here from std::mt19937_64 (whose sequence the C++ standard pins) with explicit formulas.
//
//  - Run i of a campaign with master seed S uses runSeed(S, i) (splitmix64 of S and i, 63 bits so it
//    is a valid non-negative TOML integer and plant seed).
//  - The run seed is the plant's seed (sensor noise, per-unit sensor errors) and, mixed with a hash of
//    the dispersion key, the seed of that key's draws: adding or removing one dispersion leaves the
//    draws of every other key unchanged (common random numbers between campaigns).
#include <cstdint>
#include <random>
#include <string_view>

namespace adcs::bench::campaign {

// splitmix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
std::uint64_t splitmix64(std::uint64_t x);
// FNV-1a 64 of a key (stable hash of a dispersion name).
std::uint64_t fnv1a64(std::string_view s);

std::uint64_t runSeed(std::uint64_t masterSeed, std::uint64_t runIndex);
std::uint64_t keySeed(std::uint64_t runSeed, std::string_view key);

class Draws {
 public:
  explicit Draws(std::uint64_t seed) : gen_(seed) {}
  // Uniform in [0, 1): the top 53 bits of one 64-bit output.
  double uniform01();
  // Standard normal, Box-Muller (both values used, in order).
  double normal();

 private:
  std::mt19937_64 gen_;
  bool haveSpare_ = false;
  double spare_ = 0.0;
};

}  // namespace adcs::bench::campaign
