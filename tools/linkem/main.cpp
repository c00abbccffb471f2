// pf-linkem: an emulated Ethernet link between two network namespaces, with delay, jitter and
// loss, for kernels without the netem qdisc (tools/labnet up --emulate HOST). It opens a TAP
// interface in each namespace and carries every frame from one to the other through a DelayLine
// per direction. The interfaces live as long as this process: killing it takes the link down, and
// nothing of it is ever in the namespace it was started from.
#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "link_model.hpp"

namespace {

using pf::linkem::DelayLine;
using pf::linkem::Impairment;

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "pf-linkem: " << what << "\n";
  std::exit(1);
}

int64_t now_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

struct End {
  std::string netns, interface;
  int fd = -1;
};

End parse_end(const std::string& text, const char* option) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size() ||
      text.size() - colon - 1 >= IFNAMSIZ)
    fail(std::string(option) + " '" + text +
         "': expected NETNS:INTERFACE (interface names are at most 15 characters)");
  return {text.substr(0, colon), text.substr(colon + 1)};
}

// A TAP interface created inside `end.netns` (ip netns's /run/netns/NAME); the fd stays valid
// after this thread goes back to its own namespace.
void open_tap(End& end, int home_netns) {
  const std::string path = "/run/netns/" + end.netns;
  const int ns = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (ns < 0) fail("network namespace '" + end.netns + "': " + path + ": " + std::strerror(errno));
  if (::setns(ns, CLONE_NEWNET) != 0) fail("setns into '" + end.netns + "': " + std::strerror(errno));
  ::close(ns);
  end.fd = ::open("/dev/net/tun", O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (end.fd < 0) fail(std::string("/dev/net/tun: ") + std::strerror(errno));
  ifreq request{};
  request.ifr_flags = IFF_TAP | IFF_NO_PI;
  std::strncpy(request.ifr_name, end.interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(end.fd, TUNSETIFF, &request) != 0)
    fail("TAP '" + end.interface + "' in '" + end.netns + "': " + std::strerror(errno));
  if (::setns(home_netns, CLONE_NEWNET) != 0) fail(std::string("setns back: ") + std::strerror(errno));
}

// The settings file holds "DELAY_MS [JITTER_MS [LOSS_PCT]]"; a bad one keeps the link as it is.
bool reload(const std::string& path, DelayLine& ab, DelayLine& ba) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "pf-linkem: cannot read " << path << ": the link stays " << describe(ab.impairment())
              << "\n";
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  try {
    Impairment i = pf::linkem::parse_impairment(text.str());
    i.limit = ab.impairment().limit;
    ab.set(i);
    ba.set(i);
    std::cerr << "pf-linkem: " << path << ": now " << describe(i) << ", each direction\n";
    return true;
  } catch (const std::invalid_argument& e) {
    std::cerr << "pf-linkem: " << path << ": " << e.what() << "; the link stays " << describe(ab.impairment())
              << "\n";
    return false;
  }
}

nlohmann::json counts_json(const DelayLine& line) {
  const auto& c = line.counts();
  return {{"arrived", c.arrived},
          {"lost", c.lost},
          {"overflowed", c.overflowed},
          {"delivered", c.delivered},
          {"queued", line.queued()}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pf-linkem: an emulated link between two network namespaces (a TAP in each), with one-way delay, "
      "jitter and loss in each direction. For kernels without the netem qdisc; tools/labnet starts it."};
  std::string a_text, b_text, impair, settings, ready;
  uint64_t seed = 1;
  std::size_t limit = 1000;
  app.add_option("--a", a_text, "NETNS:INTERFACE of one end (a TAP created there)")->required();
  app.add_option("--b", b_text, "NETNS:INTERFACE of the other end")->required();
  app.add_option("--impair", impair, "\"DELAY_MS [JITTER_MS [LOSS_PCT]]\" to start with (default: none)");
  app.add_option("--settings", settings, "file re-read on SIGHUP, in the --impair form");
  app.add_option("--seed", seed, "seed of the loss and jitter draws")->capture_default_str();
  app.add_option("--limit", limit, "frames queued per direction at most")->capture_default_str();
  app.add_option("--ready", ready, "file written once both interfaces exist");
  CLI11_PARSE(app, argc, argv);

  End a = parse_end(a_text, "--a"), b = parse_end(b_text, "--b");
  Impairment start;
  try {
    start = pf::linkem::parse_impairment(impair);
  } catch (const std::invalid_argument& e) {
    fail(std::string("--impair ") + e.what());
  }
  start.limit = limit;
  DelayLine ab(start, seed), ba(start, seed ^ 0x9e3779b97f4a7c15ull);

  sigset_t signals;
  sigemptyset(&signals);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&signals, s);
  ::sigprocmask(SIG_BLOCK, &signals, nullptr);
  const int sigfd = ::signalfd(-1, &signals, SFD_CLOEXEC | SFD_NONBLOCK);
  if (sigfd < 0) fail(std::string("signalfd: ") + std::strerror(errno));
  // The default slack (50 us) would add itself to every delay.
  ::prctl(PR_SET_TIMERSLACK, 1UL);

  const int home = ::open("/proc/self/ns/net", O_RDONLY | O_CLOEXEC);
  if (home < 0) fail(std::string("/proc/self/ns/net: ") + std::strerror(errno));
  open_tap(a, home);
  open_tap(b, home);
  ::close(home);
  if (!settings.empty()) {
    std::ifstream probe(settings);
    if (probe) reload(settings, ab, ba);
  }
  std::cerr << "pf-linkem: " << a.netns << ":" << a.interface << " <-> " << b.netns << ":"
            << b.interface << ", " << describe(ab.impairment()) << ", each direction\n";
  if (!ready.empty()) std::ofstream(ready) << "ready\n";

  std::vector<uint8_t> buffer(65536);
  uint64_t write_errors = 0;
  bool running = true;
  while (running) {
    // Deliver what is due, then sleep until the next due frame or the next arrival.
    const int64_t now = now_ns();
    for (auto [line, to] : {std::pair{&ab, &b}, std::pair{&ba, &a}}) {
      while (auto frame = line->pop_due(now)) {
        if (::write(to->fd, frame->data(), frame->size()) < 0) ++write_errors;
      }
    }
    int64_t wait_ns = -1;
    for (const DelayLine* line : {&ab, &ba}) {
      if (auto due = line->next_due_ns()) {
        const int64_t w = std::max<int64_t>(0, *due - now);
        wait_ns = wait_ns < 0 ? w : std::min(wait_ns, w);
      }
    }
    std::array<pollfd, 3> fds{pollfd{a.fd, POLLIN, 0}, pollfd{b.fd, POLLIN, 0}, pollfd{sigfd, POLLIN, 0}};
    timespec timeout{wait_ns / 1'000'000'000, wait_ns % 1'000'000'000};
    const int n = ::ppoll(fds.data(), fds.size(), wait_ns < 0 ? nullptr : &timeout, nullptr);
    if (n < 0 && errno != EINTR) fail(std::string("ppoll: ") + std::strerror(errno));
    if (n <= 0) continue;
    if (fds[2].revents & POLLIN) {
      signalfd_siginfo info{};
      while (::read(sigfd, &info, sizeof(info)) == sizeof(info)) {
        if (info.ssi_signo == SIGHUP) {
          if (settings.empty())
            std::cerr << "pf-linkem: SIGHUP without --settings: nothing to re-read\n";
          else
            reload(settings, ab, ba);
        } else {
          running = false;
        }
      }
    }
    for (auto [from, line] : {std::pair{&fds[0], &ab}, std::pair{&fds[1], &ba}}) {
      if (from->revents & (POLLERR | POLLHUP)) fail("a TAP interface went away (its namespace deleted?)");
      if (!(from->revents & POLLIN)) continue;
      for (;;) {
        const ssize_t got = ::read(from->fd, buffer.data(), buffer.size());
        if (got <= 0) break;
        line->push(std::vector<uint8_t>(buffer.begin(), buffer.begin() + got), now_ns());
      }
    }
  }
  const nlohmann::json report = {{"a", a_text},
                                 {"b", b_text},
                                 {"impairment", describe(ab.impairment())},
                                 {"a_to_b", counts_json(ab)},
                                 {"b_to_a", counts_json(ba)},
                                 {"write_errors", write_errors}};
  std::cerr << "pf-linkem: stopped: " << report.dump() << "\n";
  return 0;
}
