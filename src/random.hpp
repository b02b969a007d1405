#pragma once
// Random streams drawn from the world's seed. Each use has a stream of its own, so adding
// draws to one (noise) never shifts another (generators, escapes), and thread count never
// matters: draws are made serially, in a documented order.

#include <cmath>
#include <cstdint>
#include <random>

namespace formation::detail {

// What each stream is for; its value is mixed into the seed.
enum class Stream : std::uint64_t { Generators = 0, BehaviorNoise = 1, Escape = 2, Communication = 3, Sensing = 4 };

// SplitMix64's finaliser.
inline std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A uniform draw in [0, 1) that is a function of its key alone (a counter-based
// generator): the same (seed, stream, step, a, b, salt) always gives the same number,
// whichever thread asks and in whatever order, so per-link and per-pair draws need no
// shared state.
inline double keyed_uniform(std::uint64_t seed, Stream stream, std::int64_t step, std::uint64_t a, std::uint64_t b,
                            std::uint64_t salt = 0) {
  std::uint64_t z = splitmix(seed ^ (static_cast<std::uint64_t>(stream) << 56));
  z = splitmix(z ^ static_cast<std::uint64_t>(step));
  z = splitmix(z ^ a);
  z = splitmix(z ^ (b * 0x9E3779B97F4A7C15ull));
  z = splitmix(z ^ salt);
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

// A portable uniform stream: mt19937_64 is specified bit-for-bit, std distributions are not.
class Rng {
 public:
  // The generators' stream is seeded with the seed itself, as it always was.
  explicit Rng(std::uint64_t seed, Stream stream = Stream::Generators) : engine_(mix(seed, stream)) {}
  double uniform(double lo, double hi) {
    const double u = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }
  // An angle uniform in [0, 2 pi), rad.
  double angle() { return uniform(0.0, 6.283185307179586); }

 private:
  // SplitMix64's finaliser of seed and stream; the identity for the generators.
  static std::uint64_t mix(std::uint64_t seed, Stream stream) {
    if (stream == Stream::Generators) return seed;
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(stream) + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::mt19937_64 engine_;
};

}  // namespace formation::detail
