// pf-bench-faults: how long the realtime stack takes to detect a lost process and how long the
// process takes to rejoin, measured over DDS on the stack the realtime fault tests use
// (tests/faults/realtime_stack.hpp). Not a test: the numbers depend on the machine and its load.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "realtime_stack.hpp"

namespace {

using namespace pf::test::rt;
using namespace std::chrono_literals;
using nlohmann::json;

constexpr Seconds kStateTimeout{30.0};
// A vehicle cut later than its command timeout plus this did not come from the timeout alone.
constexpr double kCutSlackMs = 50.0;

struct FaultKind {
  std::string id;  // "mocap-kill"
  Service target;
  bool kill;             // SIGKILL + restart; else SIGSTOP + SIGCONT
  double period_ms;      // of the input its loss takes away (0: nobody's input)
  const char* detected;  // what the first sample showing the loss is
  const char* acted;     // what the first sample showing the safe-state action is
  const char* rejoined;  // what the first sample of the rejoined process is
};

constexpr const char* kPoseLate = "controller status pose_late (or FAILSAFE)";
constexpr const char* kPoseFailsafe = "controller status FAILSAFE";
constexpr const char* kCommandsLate = "vehicle status commands_late (or the cut)";
constexpr const char* kCommandsCut = "vehicle status motors off, commands stale";
constexpr const char* kSetpointStale = "controller reason 'set-point stale'";
constexpr const char* kNothing = "none (nobody reads the logger)";

const std::vector<FaultKind> kKinds = {
    {"mocap-kill", Service::Mocap, true, 10.0, kPoseLate, kPoseFailsafe, "pf/mocap/pose"},
    {"mocap-stop", Service::Mocap, false, 10.0, kPoseLate, kPoseFailsafe, "pf/mocap/pose"},
    {"controller-kill", Service::Controller, true, 2.0, kCommandsLate, kCommandsCut, "pf/vehicle/command"},
    {"controller-stop", Service::Controller, false, 2.0, kCommandsLate, kCommandsCut, "pf/vehicle/command"},
    {"setpoint-kill", Service::Setpoint, true, 1000.0, kSetpointStale, kSetpointStale, "pf/setpoint"},
    {"setpoint-stop", Service::Setpoint, false, 1000.0, kSetpointStale, kSetpointStale, "pf/setpoint"},
    {"logger-kill", Service::Logger, true, 0.0, kNothing, kNothing, "pf/health READY"},
    {"logger-stop", Service::Logger, false, 0.0, kNothing, kNothing, "none (it publishes nothing new)"},
};

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double at = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (at - static_cast<double>(lo));
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::filesystem::path own_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : exe.parent_path();
}

bool flying(const Snapshot& s) {
  return s.controller && s.controller->mode() == pf::msg::MODE_FLYING && s.vehicle &&
         s.vehicle->arming() == pf::msg::ARMING_ARMED && s.truth && s.truth->position()[2] > 0.8;
}

struct Repetition {
  // detection: the loss is visible on DDS; action: the safe state's first step (FAILSAFE, the cut).
  std::optional<double> detection_ms, action_ms, rejoin_ms;
  // From the last sample of the lost input this observer received before the signal: what the
  // watchdog's timeout counts from.
  std::optional<double> since_last_ms;
  double plant_stall_ms = 0.0;  // the longest step delay pf-plant logged from the fault on
  std::string end_state;
  bool ok = false;          // measured; the stack is usable for the next repetition
  bool as_defined = false;  // and the safe state reached was the defined one
};

// The longest "realtime: step N late by X us" in `log` (pf-plant logs delays over 10 steps) [ms].
double longest_stall_ms(const std::string& log) {
  double worst = 0.0;
  const std::string key = " late by ";
  for (auto at = log.find(key); at != std::string::npos; at = log.find(key, at + 1)) {
    worst = std::max(worst, std::strtod(log.c_str() + at + key.size(), nullptr) / 1000.0);
  }
  return worst;
}

class Bench {
 public:
  Bench(const FaultKind& kind, StackOptions options, double command_timeout_ms)
      : kind_(kind), command_timeout_ms_(command_timeout_ms), observer_(options.domain), stack_(options) {}

  // Starts the stack and flies it to the hover; false with `why` if that failed.
  bool start(std::string* why) {
    if (!stack_.start_all(why)) return false;
    return take_off(why);
  }

  Repetition repeat() {
    Repetition r;
    std::string why;
    // Steady hover first, so each repetition starts from the same state.
    observer_.wait_for([](const Snapshot&) { return false; }, 1.5s, alive());
    if (!flying(observer_.snapshot())) return fail(r, "not flying before the fault");
    Process& p = stack_.process(kind_.target);
    std::shared_ptr<const Trigger> detect, act;
    switch (kind_.target) {
      case Service::Mocap:
        detect = observer_.probe_controller([](const pf::msg::ControllerStatus& c) {
          return c.pose_late() || c.mode() == pf::msg::MODE_FAILSAFE;
        });
        act = observer_.probe_controller(
            [](const pf::msg::ControllerStatus& c) { return c.mode() == pf::msg::MODE_FAILSAFE; });
        break;
      case Service::Controller:
        detect = observer_.probe_vehicle([](const pf::msg::VehicleStatus& v) {
          return v.commands_late() || (!v.motors_on() && !v.command_fresh());
        });
        act = observer_.probe_vehicle(
            [](const pf::msg::VehicleStatus& v) { return !v.motors_on() && !v.command_fresh(); });
        break;
      case Service::Setpoint:
        detect = observer_.probe_controller([](const pf::msg::ControllerStatus& c) {
          return c.mode_reason().to_string().find("set-point stale") != std::string::npos;
        });
        act = detect;
        break;
      default:
        break;
    }
    observer_.reset_watch();
    plant_log_at_ = stack_.log_text(Service::Plant).size();
    const Snapshot before = observer_.snapshot();
    const auto fault_at = Clock::now();
    p.signal(kind_.kill ? SIGKILL : SIGSTOP);
    if (kind_.kill) p.wait(Seconds(10.0));
    if (detect) {
      if (!wait_fired(detect, kind_.target))
        return fail(r, std::string("not detected: no ") + kind_.detected);
      const Clock::time_point detected = *observer_.read(detect).fired_at;
      r.detection_ms = ms(detected - fault_at);
      const auto& last = kind_.target == Service::Mocap        ? before.last_pose_at
                         : kind_.target == Service::Controller ? before.last_command_at
                                                               : before.last_setpoint_at;
      if (last) r.since_last_ms = ms(detected - *last);
      if (!wait_fired(act, kind_.target))
        return fail(r, std::string("no safe-state action: no ") + kind_.acted);
      r.action_ms = ms(*observer_.read(act).fired_at - fault_at);
    }
    // Hold the input away until its safe state is complete.
    const Seconds hold = kind_.target == Service::Logger ? 2s : 3s;
    std::function<bool(const Snapshot&)> safe = [](const Snapshot&) { return true; };
    if (kind_.target == Service::Mocap) {
      safe = [](const Snapshot& s) {
        return s.truth && s.truth->position()[2] == 0.0 && s.truth->thrust() == 0.0;
      };
    } else if (kind_.target == Service::Controller) {
      safe = [](const Snapshot& s) { return s.vehicle && s.vehicle->arming() == pf::msg::ARMING_DISARMED; };
    }
    if (!wait([&](const Snapshot& s) { return safe(s) && Clock::now() - fault_at >= hold; }, kind_.target))
      return fail(r, "safe state not reached");
    const Watch during = observer_.watch();

    std::shared_ptr<const Trigger> rejoin;
    const auto previous_pid = p.pid();
    switch (kind_.target) {
      case Service::Mocap:
        rejoin = observer_.probe_pose([](const pf::msg::MocapPose&) { return true; });
        break;
      case Service::Controller:
        rejoin = observer_.probe_command([](const pf::msg::ActuatorCommand&) { return true; });
        break;
      case Service::Setpoint:
        rejoin = observer_.probe_setpoint([](const pf::msg::Setpoint&) { return true; });
        break;
      case Service::Logger:
        if (kind_.kill) {
          // The restarted logger's PID is known only after the spawn; no other logger runs.
          rejoin = observer_.probe_health([previous_pid](const pf::msg::NodeHealth& h) {
            return h.node().to_string() == "pf-logger" && h.state() == pf::msg::HEALTH_READY &&
                   h.pid() != static_cast<uint32_t>(previous_pid);
          });
        }
        break;
      default:
        break;
    }
    const auto rejoin_at = Clock::now();
    if (kind_.kill) {
      if (!stack_.start(kind_.target, &why)) return fail(r, why);
    } else {
      p.signal(SIGCONT);
    }
    if (rejoin) {
      if (!wait_fired(rejoin, std::nullopt))
        return fail(r, std::string("no ") + kind_.rejoined + " from the rejoined process");
      r.rejoin_ms = ms(*observer_.read(rejoin).fired_at - rejoin_at);
    }
    std::ostringstream state;
    state.precision(2);
    state << std::fixed;
    switch (kind_.target) {
      case Service::Mocap:
        r.as_defined = during.first_failsafe_reason.find("pose lost") != std::string::npos &&
                       during.max_descent_mps < 0.5;
        state << "FAILSAFE ("
              << during.first_failsafe_reason.substr(0, during.first_failsafe_reason.find(':'))
              << "), landed at " << during.max_descent_mps << " m/s max, motors off; re-armed, flying";
        if (!wait([](const Snapshot& s) { return s.controller && s.controller->inputs_fresh(); },
                  std::nullopt))
          return fail(r, "controller inputs never fresh again");
        if (!take_off(&why)) return fail(r, why);
        break;
      case Service::Controller:
        // Cut by the vehicle's own timeout: what a vehicle loop stalled in a DDS write misses.
        r.as_defined = *r.action_ms <= command_timeout_ms_ + kCutSlackMs;
        state << "thrust cut, disarmed; re-armed, flying";
        if (!take_off(&why)) return fail(r, why);
        break;
      case Service::Setpoint:
      case Service::Logger:
        observer_.wait_for([](const Snapshot&) { return false; }, 1s, alive());
        r.as_defined = !during.failsafe_seen;
        state << (during.failsafe_seen ? "FAILSAFE (" + during.first_failsafe_reason + ")"
                                       : "flying, no failsafe");
        if (kind_.target == Service::Setpoint) state << ", held the last set-point";
        if (during.distance_samples > 0) state << " (max error " << during.max_distance_m << " m)";
        if (!flying(observer_.snapshot())) return fail(r, "not flying after the rejoin");
        break;
      default:
        break;
    }
    r.plant_stall_ms = plant_stall();
    if (r.plant_stall_ms > 0) state << "; plant stalled " << static_cast<int>(r.plant_stall_ms) << " ms";
    r.end_state = (r.as_defined ? "" : "NOT THE DEFINED SAFE STATE: ") + state.str();
    r.ok = true;
    return r;
  }

  std::map<Service, int> stop() { return stack_.stop_all(Seconds(20.0)); }

 private:
  std::function<bool()> alive(std::optional<Service> except = std::nullopt) {
    return [this, except] { return stack_.dead(except).empty(); };
  }
  bool wait(const std::function<bool(const Snapshot&)>& done, std::optional<Service> except) {
    return observer_.wait_for(done, kStateTimeout, alive(except));
  }
  bool wait_fired(const std::shared_ptr<const Trigger>& t, std::optional<Service> except) {
    return observer_.wait_fired(t, kStateTimeout, alive(except));
  }
  bool take_off(std::string* why) {
    std::string out;
    if (stack_.arm(30.0, &out) != 0) {
      *why = "arm failed: " + out;
      return false;
    }
    if (!wait(flying, std::nullopt)) {
      const auto dead = stack_.dead();
      *why = "no take-off" + (dead.empty() ? std::string() : ": not running " + dead.front());
      return false;
    }
    return true;
  }
  double plant_stall() {
    const std::string log = stack_.log_text(Service::Plant);
    return longest_stall_ms(log.size() > plant_log_at_ ? log.substr(plant_log_at_) : "");
  }
  Repetition& fail(Repetition& r, const std::string& why) {
    const auto dead = stack_.dead();
    const Snapshot s = observer_.snapshot();
    r.plant_stall_ms = plant_stall();
    std::ostringstream text;
    text << "FAILED: " << why;
    if (!dead.empty()) text << " (not running: " << dead.front() << ")";
    if (s.controller) text << "; controller: " << s.controller->mode_reason().to_string();
    if (s.vehicle) text << "; vehicle: " << s.vehicle->reason().to_string();
    if (r.plant_stall_ms > 0) text << "; plant stalled " << static_cast<int>(r.plant_stall_ms) << " ms";
    r.end_state = text.str();
    return r;
  }

  const FaultKind& kind_;
  double command_timeout_ms_;
  Observer observer_;
  RealtimeStack stack_;
  std::size_t plant_log_at_ = 0;
};

std::string cell(const std::optional<double>& v, const char* format) {
  if (!v || std::isnan(*v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, *v);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 5;
  int domain = 91;
  std::string faults =
      "mocap-kill,mocap-stop,controller-kill,controller-stop,setpoint-kill,setpoint-stop,logger-kill,logger-"
      "stop";
  std::string plant_config, controller_config, label;
  double command_timeout_s = 0.05;
  std::filesystem::path out = own_dir().parent_path() / "bench" / "faults.json";
  std::filesystem::path runs;
  CLI::App app{
      "pf-bench-faults: detection and rejoin times of the realtime stack when one process is killed\n"
      "(SIGKILL, then restarted) or stopped (SIGSTOP, then SIGCONT) during a hover at 1 m. Detection: from\n"
      "the signal to the first DDS sample showing the loss (pose_late, commands_late); action: to the first\n"
      "showing the safe state's first step (FAILSAFE, the cut); rejoin: from the restart or SIGCONT to\n"
      "the first sample the rejoined process publishes. Not a test: run it on an idle machine."};
  app.add_option("--repeat", repeat, "Repetitions per fault")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--faults", faults, "Comma-separated faults")->capture_default_str();
  app.add_option("--plant-config", plant_config, "--config for pf-plant (e.g. a shorter command timeout)");
  app.add_option("--controller-config", controller_config, "--config for pf-controller");
  app.add_option("--command-timeout", command_timeout_s,
                 "The plant's safety.command_timeout_s [s], what a controller fault's cut is judged by")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--label", label, "Name of this run in the JSON");
  app.add_option("--out", out, "JSON results")->capture_default_str();
  app.add_option("--runs", runs, "Directory for the services' logs (default: beside --out)");
  CLI11_PARSE(app, argc, argv);
  if (runs.empty()) runs = out.parent_path() / ("faults-runs" + (label.empty() ? "" : "-" + label));

  std::vector<const FaultKind*> chosen;
  std::stringstream list(faults);
  for (std::string id; std::getline(list, id, ',');) {
    const auto it =
        std::find_if(kKinds.begin(), kKinds.end(), [&](const FaultKind& k) { return k.id == id; });
    if (it == kKinds.end()) {
      std::cerr << "pf-bench-faults: unknown fault '" << id << "'\n";
      return 2;
    }
    chosen.push_back(&*it);
  }

  const std::string load_before = load_average();
  json results = json::array();
  std::vector<std::string> rows;
  for (const FaultKind* kind : chosen) {
    std::filesystem::remove_all(runs / kind->id);
    StackOptions options;
    options.dir = runs / kind->id;
    options.bin_dir = own_dir();
    options.domain = domain;
    options.mission = "hover";
    options.plant_config = plant_config;
    options.controller_config = controller_config;
    int failed = 0;
    double worst_stall = 0.0;
    std::vector<Repetition> reps;
    // A failed repetition leaves the stack in an unknown state: the next one gets a fresh stack.
    for (int attempt = 1; static_cast<int>(reps.size()) < repeat; ++attempt) {
      options.dir = runs / kind->id / ("stack-" + std::to_string(attempt));
      Bench bench(*kind, options, command_timeout_s * 1000.0);
      std::string why;
      bool ok = bench.start(&why);
      if (!ok) {
        Repetition r;
        r.end_state = "FAILED: " + why;
        reps.push_back(r);
        std::cerr << kind->id << " #" << reps.size() << ": " << r.end_state << std::endl;
      }
      while (ok && static_cast<int>(reps.size()) < repeat) {
        reps.push_back(bench.repeat());
        ok = reps.back().ok;
        std::cerr << kind->id << " #" << reps.size() << ": detection "
                  << cell(reps.back().detection_ms, "%.1f") << " ms, action "
                  << cell(reps.back().action_ms, "%.1f") << " ms, rejoin "
                  << cell(reps.back().rejoin_ms, "%.1f") << " ms; " << reps.back().end_state << std::endl;
      }
      bench.stop();
    }
    std::vector<double> detection, action, rejoin, since_last;
    json states = json::array();
    for (const auto& r : reps) {
      failed += r.ok && r.as_defined ? 0 : 1;
      worst_stall = std::max(worst_stall, r.plant_stall_ms);
      if (r.detection_ms) detection.push_back(*r.detection_ms);
      if (r.action_ms) action.push_back(*r.action_ms);
      if (r.since_last_ms) since_last.push_back(*r.since_last_ms);
      if (r.rejoin_ms) rejoin.push_back(*r.rejoin_ms);
      states.push_back(r.end_state);
    }
    auto stat = [](const std::vector<double>& v, double p) {
      return v.empty() ? std::optional<double>() : std::optional<double>(percentile(v, p));
    };
    auto periods = [&](const std::optional<double>& v) {
      return v && kind->period_ms > 0 ? std::optional<double>(*v / kind->period_ms) : std::optional<double>();
    };
    const auto d50 = stat(detection, 0.5), dmax = stat(detection, 1.0), r50 = stat(rejoin, 0.5),
               rmax = stat(rejoin, 1.0), l50 = stat(since_last, 0.5), lmax = stat(since_last, 1.0),
               a50 = stat(action, 0.5), amax = stat(action, 1.0);
    auto j = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
    // The table shows the first successful repetition's end state, and how many failed.
    const auto first_ok =
        std::find_if(reps.begin(), reps.end(), [](const Repetition& r) { return r.ok && r.as_defined; });
    std::string end_state = first_ok == reps.end() ? reps.front().end_state : first_ok->end_state;
    if (failed > 0)
      end_state = std::to_string(failed) + " of " + std::to_string(reps.size()) + " FAILED; " + end_state;
    results.push_back({{"fault", kind->id},
                       {"repetitions", reps.size()},
                       {"failed", failed},
                       {"plant_stall_max_ms", worst_stall},
                       {"lost_input_period_ms", kind->period_ms},
                       {"detected_by", kind->detected},
                       {"action_by", kind->acted},
                       {"action_ms", action},
                       {"action_p50_ms", j(a50)},
                       {"action_max_ms", j(amax)},
                       {"rejoined_by", kind->rejoined},
                       {"detection_ms", detection},
                       {"rejoin_ms", rejoin},
                       {"since_last_input_ms", since_last},
                       {"since_last_input_p50_ms", j(l50)},
                       {"since_last_input_max_ms", j(lmax)},
                       {"since_last_input_p50_periods", j(periods(l50))},
                       {"since_last_input_max_periods", j(periods(lmax))},
                       {"detection_p50_ms", j(d50)},
                       {"detection_max_ms", j(dmax)},
                       {"detection_p50_periods", j(periods(d50))},
                       {"detection_max_periods", j(periods(dmax))},
                       {"rejoin_p50_ms", j(r50)},
                       {"rejoin_max_ms", j(rmax)},
                       {"end_states", states}});
    char row[512];
    std::snprintf(row, sizeof row, "%-16s %2zu  %9s %9s  %7s %7s  %9s %9s  %9s %7s  %9s %9s  %9s  %s",
                  kind->id.c_str(), reps.size(), cell(d50, "%.1f").c_str(), cell(dmax, "%.1f").c_str(),
                  cell(periods(d50), "%.1f").c_str(), cell(periods(dmax), "%.1f").c_str(),
                  cell(a50, "%.1f").c_str(), cell(amax, "%.1f").c_str(), cell(l50, "%.1f").c_str(),
                  cell(periods(l50), "%.1f").c_str(), cell(r50, "%.1f").c_str(), cell(rmax, "%.1f").c_str(),
                  cell(worst_stall, "%.0f").c_str(), end_state.c_str());
    rows.push_back(row);
  }

  // "since last": from the last sample of the lost input received before the signal, which is
  // where the watchdog's timeout starts.
  std::printf("%-16s %2s  %9s %9s  %7s %7s  %9s %9s  %9s %7s  %9s %9s  %9s  %s\n", "fault", "n", "detect",
              "detect", "periods", "periods", "action", "action", "since", "periods", "rejoin", "rejoin",
              "plant", "end state");
  std::printf("%-16s %2s  %9s %9s  %7s %7s  %9s %9s  %9s %7s  %9s %9s  %9s\n", "", "", "p50 [ms]", "max [ms]",
              "p50", "max", "p50 [ms]", "max [ms]", "last p50", "p50", "p50 [ms]", "max [ms]", "stall[ms]");
  for (const auto& r : rows) std::printf("%s\n", r.c_str());
  const json doc = {{"benchmark", "faults-realtime"},
                    {"label", label},
                    {"host_cores", sysconf(_SC_NPROCESSORS_ONLN)},
                    {"load_average_before", load_before},
                    {"load_average_after", load_average()},
                    {"plant_config", plant_config},
                    {"controller_config", controller_config},
                    {"repeat", repeat},
                    {"results", results}};
  std::filesystem::create_directories(out.parent_path());
  std::ofstream(out) << doc.dump(2) << "\n";
  std::printf("results: %s\n", out.c_str());
  return 0;
}
