#include "mocap_source/frame.hpp"

#include <ctime>

namespace pf::mocap_source {

const char* to_string(ParseError e) {
  switch (e) {
    case ParseError::None:
      return "none";
    case ParseError::Truncated:
      return "truncated";
    case ParseError::BadSize:
      return "bad size";
    case ParseError::HugeCount:
      return "huge count";
    case ParseError::NotFinite:
      return "not finite";
    case ParseError::UnknownMessage:
      return "unknown message";
    case ParseError::BadVersion:
      return "bad version";
  }
  return "?";
}

uint64_t realtime_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<uint64_t>(ts.tv_nsec);
}

}  // namespace pf::mocap_source
