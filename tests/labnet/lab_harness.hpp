#pragma once
// A tools/labnet lab owned by one test: brought up under a name of its own (the test's pid), torn
// down by the destructor on every way out of the test, failed assertions included.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "realtime_stack.hpp"
#include "test_files.hpp"

namespace pf::test {

class Lab {
 public:
  explicit Lab(std::string tag = "c") : name_(tag + std::to_string(::getpid() % 1000000)) {}
  ~Lab() { down(); }
  Lab(const Lab&) = delete;
  Lab& operator=(const Lab&) = delete;

  // `emulate`: hosts whose link is carried by pf-linkem (delay and loss without netem).
  // `hosts`: the namespaces to make (labnet's default: mocap ground vehicle).
  bool up(std::string* out, const std::string& emulate = "", const std::string& hosts = "") {
    std::vector<std::string> args = {"up"};
    if (!emulate.empty()) args.insert(args.end(), {"--emulate", emulate});
    if (!hosts.empty()) args.insert(args.end(), {"--hosts", hosts});
    return run(args, out) == 0;
  }
  // What `down` printed: pf-linkem's per-direction counts among it.
  std::string down() {
    std::string out;
    if (up_) run({"down"}, &out);
    up_ = false;
    return out;
  }
  bool netem(const std::string& host, double delay_ms, double jitter_ms, double loss_pct, std::string* out) {
    return run({"netem", host, number(delay_ms), number(jitter_ms), number(loss_pct)}, out) == 0;
  }
  std::string addr(const std::string& host) {
    std::string out;
    run({"addr", host}, &out);
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  }
  std::string netns(const std::string& host) const { return "pf-" + name_ + "-" + host; }
  const std::string& name() const { return name_; }

 private:
  static std::string number(double v) { return std::to_string(v); }
  int run(std::vector<std::string> args, std::string* out) {
    std::vector<std::string> argv = {source("tools/labnet")};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--name", name_});
    const auto dir = std::filesystem::temp_directory_path();
    const auto o = dir / ("labnet-" + name_ + ".out"), e = dir / ("labnet-" + name_ + ".err");
    const int rc = rt::run_program(argv, o, e, rt::Seconds(60.0));
    if (args[0] == "up" && rc == 0) up_ = true;
    if (out) *out = read_file(o) + read_file(e);
    return rc;
  }
  std::string name_;
  bool up_ = false;
};

}  // namespace pf::test
