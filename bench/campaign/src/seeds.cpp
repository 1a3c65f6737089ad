#include "adcs/bench/campaign/seeds.hpp"

#include <cmath>

namespace adcs::bench::campaign {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  return h;
}

std::uint64_t runSeed(std::uint64_t masterSeed, std::uint64_t runIndex) {
  return splitmix64(splitmix64(masterSeed) ^ splitmix64(runIndex + 0x632BE59BD9B4E019ULL)) >> 1U;
}

std::uint64_t keySeed(std::uint64_t seed, std::string_view key) { return splitmix64(seed ^ fnv1a64(key)); }

double Draws::uniform01() { return static_cast<double>(gen_() >> 11U) * 0x1.0p-53; }

double Draws::normal() {
  if (haveSpare_) {
    haveSpare_ = false;
    return spare_;
  }
  // u1 in (0, 1] so the logarithm is finite.
  const double u1 = 1.0 - uniform01();
  const double u2 = uniform01();
  const double r = std::sqrt(-2.0 * std::log(u1));
  constexpr double kTwoPi = 6.283185307179586;
  spare_ = r * std::sin(kTwoPi * u2);
  haveSpare_ = true;
  return r * std::cos(kTwoPi * u2);
}

}  // namespace adcs::bench::campaign
