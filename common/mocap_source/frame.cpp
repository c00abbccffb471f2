#include "mocap_source/frame.hpp"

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

}  // namespace pf::mocap_source
