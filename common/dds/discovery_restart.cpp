#include "dds/discovery_restart.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace pf::dds {

std::chrono::milliseconds discovery_restart_wait(std::optional<std::chrono::milliseconds> previous_alive_age,
                                                 std::chrono::milliseconds lease,
                                                 std::chrono::milliseconds margin) {
  if (!previous_alive_age) return std::chrono::milliseconds{0};
  const auto age = std::max(*previous_alive_age, std::chrono::milliseconds{0});
  return std::max(lease + margin - age, std::chrono::milliseconds{0});
}

DiscoveryAliveMarker::DiscoveryAliveMarker(const std::filesystem::path& state_dir, std::size_t server_id)
    : path_(state_dir / ("server-" + std::to_string(server_id) + ".alive")) {}

std::optional<std::chrono::milliseconds> DiscoveryAliveMarker::age() const {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return std::nullopt;
  // Wall clock: the marker outlives the process, and steady clocks do not compare across processes
  // after a reboot (a reboot takes longer than any lease anyway).
  struct timespec now {};
  ::clock_gettime(CLOCK_REALTIME, &now);
  const auto ns = (static_cast<long long>(now.tv_sec) - st.st_mtim.tv_sec) * 1'000'000'000LL +
                  (now.tv_nsec - st.st_mtim.tv_nsec);
  return std::chrono::milliseconds{std::max(ns, 0LL) / 1'000'000};
}

void DiscoveryAliveMarker::touch() const {
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0 || ::futimens(fd, nullptr) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(path_.string() + ": cannot keep the discovery server's alive marker: " + why);
  }
  ::close(fd);
}

}  // namespace pf::dds
