#pragma once
// Counter-based random streams (Salmon et al. 2011, "Parallel random numbers: as easy as
// 1, 2, 3"; Random123's Philox4x64-10). A draw is a pure function of
//   key = (campaign seed, stream id)   and   counter = (c0, c1, c2, c3),
// so a sample's inputs never depend on thread count or order, and each dispersed key gets
// its own stream id (a hash of its name): adding or removing one dispersion leaves every
// other key's draws unchanged.
#include <Random123/philox.h>

#include <array>
#include <cstdint>
#include <string_view>

namespace perilune::engine {

// FNV-1a 64-bit hash of a name (stable across platforms and runs).
constexpr std::uint64_t stream_id(std::string_view name) {
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t id) : key_{{seed, id}} {}

  // Four independent 64-bit words for counter (a, b, c).
  std::array<std::uint64_t, 4> bits(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0) const {
    r123::Philox4x64::ctr_type ctr = {{a, b, c, 0}};
    const auto out = gen_(ctr, key_);
    return {out.v[0], out.v[1], out.v[2], out.v[3]};
  }

  // Uniform in the open interval (0, 1) with 53 random bits.
  static double to_unit(std::uint64_t x) { return (static_cast<double>(x >> 11) + 0.5) * 0x1.0p-53; }

  double uniform(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0) const {
    return to_unit(bits(a, b, c)[0]);
  }

 private:
  r123::Philox4x64::key_type key_;
  r123::Philox4x64 gen_;
};

}  // namespace perilune::engine
