#pragma once

#include <stdexcept>
#include <string>

namespace pf::dds {

// Every failure of the DDS layer that a caller can act on (bad XML, unknown profile or topic,
// refused environment) surfaces as this, with a one-line message naming what and where.
class DdsError : public std::runtime_error {
public:
    explicit DdsError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace pf::dds
