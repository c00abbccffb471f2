// pf-fuzz-rtps: sends malformed datagrams (random bytes, RTPS messages with mutated submessages)
// to the UDP ports of running passiflight processes, and says whether they survived. Loopback only:
// it sends from 127.0.0.1 to 127.0.0.1 and skips any socket bound elsewhere.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "rtps_mutator.hpp"
#include "udp_ports.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr uint32_t kLoopback = 0x7f000001;

struct Target {
  pid_t pid = 0;  // 0: given as --port
  uint16_t port = 0;
};

// Alive and not a zombie: a killed child stays in the table until its parent reaps it.
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto paren = text.rfind(')');
  if (paren == std::string::npos || paren + 2 >= text.size()) return false;
  return text[paren + 2] != 'Z' && text[paren + 2] != 'X';
}

std::vector<Target> find_targets(const std::vector<pid_t>& pids, const std::vector<uint16_t>& ports) {
  std::vector<Target> targets;
  for (const pid_t pid : pids) {
    std::size_t found = 0;
    for (const auto& s : pf::fuzz::udp_sockets_of(pid)) {
      if (s.address_host_order != kLoopback && s.address_host_order != 0) {
        std::cerr << "pf-fuzz-rtps: skipping pid " << pid << " port " << s.port
                  << ": bound to a non-loopback address\n";
        continue;
      }
      targets.push_back({pid, s.port});
      ++found;
    }
    if (found == 0)
      throw std::runtime_error("pid " + std::to_string(pid) + " has no UDP socket on 127.0.0.1");
  }
  for (const uint16_t port : ports) targets.push_back({0, port});
  return targets;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Send malformed datagrams (random bytes; RTPS headers with mutated submessages: lying lengths, unknown "
      "ids, truncations, Fast DDS statistics submessages) to every UDP port of the given processes on "
      "127.0.0.1, round robin, and report whether each process is still alive. Exit 0: all sent and every "
      "process alive; 3: a process died; 1: error."};
  std::vector<pid_t> pids;
  std::vector<uint16_t> ports;
  uint64_t count = 100000, seed = 1;
  double rate = 20000.0;
  bool json = false;
  app.add_option("--pid", pids, "Process whose UDP ports to target (repeatable)");
  app.add_option("--port", ports, "A UDP port on 127.0.0.1 to target (repeatable)");
  app.add_option("--count", count, "Datagrams in all, spread over the targets")->capture_default_str();
  app.add_option("--rate", rate, "Datagrams per second (0: as fast as possible)")->capture_default_str();
  app.add_option("--seed", seed, "Seed of the mutations (a run is replayable)")->capture_default_str();
  app.add_flag("--json", json, "Print the result as one JSON object");
  CLI11_PARSE(app, argc, argv);
  if (pids.empty() && ports.empty()) {
    std::cerr << "pf-fuzz-rtps: no target: give --pid or --port\n";
    return 1;
  }
  std::vector<Target> targets;
  try {
    targets = find_targets(pids, ports);
  } catch (const std::exception& e) {
    std::cerr << "pf-fuzz-rtps: " << e.what() << "\n";
    return 1;
  }

  const int sock = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in self{};
  self.sin_family = AF_INET;
  self.sin_addr.s_addr = htonl(kLoopback);
  if (sock < 0 || ::bind(sock, reinterpret_cast<sockaddr*>(&self), sizeof(self)) != 0) {
    std::perror("pf-fuzz-rtps: socket on 127.0.0.1");
    return 1;
  }
  std::cerr << "pf-fuzz-rtps: " << count << " datagrams to " << targets.size() << " ports, seed " << seed
            << "\n";

  pf::fuzz::RtpsMutator mutator(seed);
  std::map<std::string, uint64_t> per_kind;
  uint64_t sent = 0, send_errors = 0;
  const auto start = Clock::now();
  auto next_progress = start + std::chrono::seconds(1);
  std::set<pid_t> dead;
  for (uint64_t i = 0; i < count; ++i) {
    const Target& t = targets[i % targets.size()];
    pf::fuzz::Mutation kind{};
    const auto datagram = mutator.next(&kind);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(kLoopback);
    to.sin_port = htons(t.port);
    // A closed port answers with ICMP, which a later send reports as ECONNREFUSED: not an error here.
    if (::sendto(sock, datagram.data(), datagram.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to)) <
        0) {
      ++send_errors;
    } else {
      ++sent;
      ++per_kind[std::string(pf::fuzz::mutation_name(kind))];
    }
    if (rate > 0.0) {
      const auto due = start + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(static_cast<double>(i + 1) / rate));
      if (due > Clock::now()) std::this_thread::sleep_until(due);
    }
    if (Clock::now() >= next_progress) {
      for (const pid_t pid : pids) {
        if (!alive(pid)) dead.insert(pid);
      }
      std::cerr << "pf-fuzz-rtps: " << i + 1 << "/" << count << " sent"
                << (dead.empty() ? "" : ", " + std::to_string(dead.size()) + " process(es) dead") << "\n";
      next_progress += std::chrono::seconds(1);
    }
  }
  ::close(sock);
  // Give the receivers a moment to finish the last datagrams before judging.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (const pid_t pid : pids) {
    if (!alive(pid)) dead.insert(pid);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();

  if (json) {
    nlohmann::json out{{"sent", sent},
                       {"send_errors", send_errors},
                       {"seconds", seconds},
                       {"ports", targets.size()},
                       {"seed", seed},
                       {"per_kind", per_kind},
                       {"dead", std::vector<pid_t>(dead.begin(), dead.end())}};
    std::cout << out.dump() << "\n";
  } else {
    std::cout << "sent " << sent << " datagrams to " << targets.size() << " ports in " << seconds << " s ("
              << send_errors << " refused)\n";
    for (const pid_t pid : pids)
      std::cout << "pid " << pid << (dead.count(pid) ? ": DIED" : ": alive") << "\n";
  }
  return dead.empty() ? 0 : 3;
}
