#include "rtps_mutator.hpp"

#include <array>

namespace pf::fuzz {
namespace {

constexpr std::size_t kMaxDatagram = 1472;
// Submessage ids of RTPS 2.x (spec, table 8.13) and Fast DDS's vendor statistics submessage.
constexpr std::array<uint8_t, 14> kKnownIds = {0x01, 0x06, 0x07, 0x08, 0x09, 0x0c, 0x0d,
                                               0x0e, 0x0f, 0x12, 0x13, 0x15, 0x16, 0x80};
constexpr uint8_t kStatisticsId = 0x80;
// Fast DDS 2.9's statistics payload: a locator (24), a timestamp (8), a sequence (24 with padding).
constexpr uint16_t kStatisticsPayload = 56;

}  // namespace

std::string_view mutation_name(Mutation m) {
  switch (m) {
    case Mutation::RandomBytes:
      return "random-bytes";
    case Mutation::BadLengths:
      return "bad-lengths";
    case Mutation::UnknownIds:
      return "unknown-ids";
    case Mutation::Truncated:
      return "truncated";
    case Mutation::Statistics:
      return "statistics";
    case Mutation::kCount:
      break;
  }
  return "?";
}

void RtpsMutator::random_bytes(std::vector<uint8_t>& out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<uint8_t>(rng_()));
}

void RtpsMutator::header(std::vector<uint8_t>& out) {
  out.insert(out.end(), {'R', 'T', 'P', 'S', 2, static_cast<uint8_t>(1 + below(4)), 0x01, 0x0f});
  random_bytes(out, 12);  // GUID prefix of a participant nobody knows
}

uint8_t RtpsMutator::known_id() { return kKnownIds[below(kKnownIds.size())]; }

void RtpsMutator::submessage(std::vector<uint8_t>& out, uint8_t id, bool lie_about_length) {
  const bool little_endian = below(4) != 0;
  const uint8_t flags = static_cast<uint8_t>((rng_() & 0xfe) | (little_endian ? 1 : 0));
  const uint16_t body =
      id == kStatisticsId && below(2) == 0 ? kStatisticsPayload : static_cast<uint16_t>(below(200));
  uint16_t declared = body;
  if (lie_about_length) {
    switch (below(4)) {
      case 0:
        declared = 0;
        break;  // "to the end of the message"
      case 1:
        declared = static_cast<uint16_t>(body + 1 + below(2000));
        break;
      case 2:
        declared = static_cast<uint16_t>(body / 2);
        break;
      default:
        declared = static_cast<uint16_t>(rng_());
        break;
    }
  }
  out.push_back(id);
  out.push_back(flags);
  if (little_endian) {
    out.push_back(static_cast<uint8_t>(declared & 0xff));
    out.push_back(static_cast<uint8_t>(declared >> 8));
  } else {
    out.push_back(static_cast<uint8_t>(declared >> 8));
    out.push_back(static_cast<uint8_t>(declared & 0xff));
  }
  random_bytes(out, body);
}

std::vector<uint8_t> RtpsMutator::next(Mutation* kind) {
  const auto m = static_cast<Mutation>(count_++ % static_cast<uint64_t>(Mutation::kCount));
  if (kind != nullptr) *kind = m;
  std::vector<uint8_t> out;
  out.reserve(kMaxDatagram);
  if (m == Mutation::RandomBytes) {
    random_bytes(out, 1 + below(kMaxDatagram));
    // Half of them start like RTPS, so they get past the first check of a receiver.
    if (below(2) == 0 && out.size() >= 4) out[0] = 'R', out[1] = 'T', out[2] = 'P', out[3] = 'S';
    return out;
  }
  header(out);
  const uint32_t submessages = 1 + below(5);
  for (uint32_t i = 0; i < submessages && out.size() < kMaxDatagram - 260; ++i) {
    switch (m) {
      case Mutation::BadLengths:
        submessage(out, known_id(), true);
        break;
      case Mutation::UnknownIds:
        submessage(out, static_cast<uint8_t>(below(2) == 0 ? 0x81 + below(0x7f) : 0x17 + below(0x69)),
                   below(3) == 0);
        break;
      case Mutation::Truncated:
        submessage(out, known_id(), false);
        break;
      case Mutation::Statistics:
        // The statistics submessage last (where Fast DDS puts it), after plausible ones.
        submessage(out, i + 1 == submessages ? kStatisticsId : known_id(), below(2) == 0);
        break;
      default:
        break;
    }
  }
  if (m == Mutation::Truncated) out.resize(20 + below(static_cast<uint32_t>(out.size() - 20)));
  if (out.size() > kMaxDatagram) out.resize(kMaxDatagram);
  return out;
}

}  // namespace pf::fuzz
