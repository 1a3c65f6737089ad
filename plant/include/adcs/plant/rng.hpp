#pragma once
// Deterministic random numbers for the plant. Own generator and transforms (not <random>'s
// distributions, whose algorithms are implementation-defined) so that a seed gives the same truth with
// any standard library. Every model draws from its own stream, derived from the scenario seed and a
// stream id, so switching one model off does not change the sequence another model sees.
#include <cstdint>

namespace adcs::plant {

enum class RngStream : std::uint64_t {
  UnitErrors = 1,  // per-unit constant errors drawn at construction
  Magnetometer,
  Gyroscope,
  SunSensor,
  Temperature,
  Gnss,
  TorqueNoise,
  ResidualDipole,
  Faults,
  MagnetometerUnit,
  GyroscopeUnit,
  TemperatureUnit,
};

// xoshiro256** (Blackman & Vigna 2018) seeded through splitmix64.
class Rng {
 public:
  Rng() : Rng(0, RngStream::UnitErrors) {}
  Rng(std::uint64_t seed, RngStream stream);
  std::uint64_t next();
  double uniform();                   // [0, 1)
  double uniformSymmetric(double bound);  // [-bound, bound)
  double normal();                    // N(0, 1), Box-Muller (both values used)
  int poisson1();                     // Poisson with lambda = 1 (Knuth)
  bool bernoulli(double p) { return uniform() < p; }

 private:
  std::uint64_t s_[4]{};
  bool hasSpare_ = false;
  double spare_ = 0.0;
};

}  // namespace adcs::plant
