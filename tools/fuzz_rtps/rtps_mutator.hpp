#pragma once
// Datagrams a hostile or broken peer could send to an RTPS port: random bytes, and messages with a
// valid RTPS header whose submessages are mutated (lengths that lie, unknown ids, truncations,
// Fast DDS's statistics submessage with a wrong size). Deterministic for a seed, so a crash found
// once can be replayed.
#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace pf::fuzz {

enum class Mutation : int { RandomBytes, BadLengths, UnknownIds, Truncated, Statistics, kCount };

std::string_view mutation_name(Mutation m);

class RtpsMutator {
 public:
  explicit RtpsMutator(uint64_t seed) : rng_(seed) {}

  // The next datagram (at most 1472 bytes, one unfragmented UDP payload on loopback) and what kind
  // it is, cycling through the mutations so every kind is sent equally often.
  std::vector<uint8_t> next(Mutation* kind = nullptr);

 private:
  void header(std::vector<uint8_t>& out);
  void submessage(std::vector<uint8_t>& out, uint8_t id, bool lie_about_length);
  uint8_t known_id();
  uint32_t below(uint32_t n) { return std::uniform_int_distribution<uint32_t>(0, n - 1)(rng_); }
  void random_bytes(std::vector<uint8_t>& out, std::size_t n);

  std::mt19937_64 rng_;
  uint64_t count_ = 0;
};

}  // namespace pf::fuzz
