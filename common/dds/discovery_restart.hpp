// A discovery server that comes back under the same identity (GUID prefix) while its clients still
// hold the old one's state is not heard: each client's builtin readers keep the old instance's
// sequence numbers, drop the new instance's data as already seen, and any message from it renews
// the old lease, so they never let it go. Newcomers then took 3 to 16 s to join through it, even
// as a BACKUP server. Once a client's lease on the server has run out it unmatches the server with
// all of its state and pings it again, and a server started after that is greeted as a new one
// (newcomers join as fast as through a fresh server). So a server keeps an alive marker, and one
// that finds a recent marker at start waits until the old instance's lease is over everywhere.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>

namespace pf::dds {

// A lab discovery server's lease: clients forget a server silent for this long. Short, so a
// restart waits little; the server announces itself often enough (kDiscoveryServerAnnouncement)
// that a lossy link does not run it out (and if one does, the client only pings the server again:
// the matches made through it stay).
inline constexpr std::chrono::milliseconds kDiscoveryServerLease{2000};
inline constexpr std::chrono::milliseconds kDiscoveryServerAnnouncement{250};
// Beyond the lease: lease timers firing late, and the marker's own touch period.
inline constexpr std::chrono::milliseconds kDiscoveryRestartMargin{500};
inline constexpr std::chrono::milliseconds kDiscoveryAlivePeriod{200};

// How long a starting server waits, given how long ago the previous one was last seen alive
// (nullopt: no trace of one). Zero once lease + margin have passed.
std::chrono::milliseconds discovery_restart_wait(std::optional<std::chrono::milliseconds> previous_alive_age,
                                                 std::chrono::milliseconds lease = kDiscoveryServerLease,
                                                 std::chrono::milliseconds margin = kDiscoveryRestartMargin);

// "server-<id>.alive" in the server's state directory; its modification time is the last moment
// the server was known alive.
class DiscoveryAliveMarker {
 public:
  DiscoveryAliveMarker(const std::filesystem::path& state_dir, std::size_t server_id);
  // How long ago the marker was last touched; nullopt if there is none. A marker from the future
  // (clock set back) counts as just touched.
  std::optional<std::chrono::milliseconds> age() const;
  // Creates or touches it; throws std::runtime_error naming the file if it cannot.
  void touch() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace pf::dds
