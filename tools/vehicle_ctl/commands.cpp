#include "vehicle_ctl/commands.hpp"

#include <algorithm>
#include <cstdio>

#include "vehicle_ctl/vehicle_link.hpp"

namespace pf::vehicle_ctl {
namespace {

using std::chrono::duration;
using std::chrono::milliseconds;

constexpr auto kProgressPeriod = std::chrono::seconds(1);
// After the first reader of pf/vehicle/control matched, how long to give the others (vehicle,
// controller, recorder) before sending: the topic is volatile, so a reader that matches later
// never sees the sample. Re-sending (below) covers one that takes longer still.
constexpr milliseconds kMatchSettle{250};

// Readers keep matching for a while after the first (with DDS-Security each one after its own
// handshake): wait until none has matched for kMatchSettle, or the deadline. Returns how many.
int settle_control_readers(const VehicleLink& link, Clock::time_point deadline) {
  int matched = link.control_readers();
  while (Clock::now() < deadline &&
         link.wait_control_readers(matched + 1, std::min(deadline, Clock::now() + kMatchSettle))) {
    matched = link.control_readers();
  }
  return link.control_readers();
}
// KILL and ARM are repeated often while unanswered: a KILL must land even if the vehicle's reader
// matched late, and an ARM must reach a controller whose reader did.
constexpr milliseconds kFastResend{200};
// A KILL cannot wait for discovery's pace: the vehicle's reader may match a few hundred ms after
// the controller's (seen in a test: the plant cut 0.4 s after the controller idled), and each
// repeat costs one small sample.
constexpr milliseconds kKillResend{20};
constexpr milliseconds kResend{1000};
// `status` without --watch: the controller publishes its status only while its position loop
// runs, best effort, so it gets this long after the vehicle's.
constexpr milliseconds kStatusControllerGrace{1000};

Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(duration<double>(s)); }
double since(Clock::time_point t) { return duration<double>(Clock::now() - t).count(); }

void print_line(const std::string& line) {
  std::fputs(line.c_str(), stdout);
  if (line.empty() || line.back() != '\n') std::fputc('\n', stdout);
  // Also when stdout is a file (pf-launch's arm.log): progress must show up as it happens.
  std::fflush(stdout);
}

void print(const Options& o, const std::string& text, const nlohmann::json& json) {
  print_line(o.json ? json.dump() : text);
}

// Waits (printing progress once a second) until the vehicle is armable or armed, is killed
// (waiting cannot help then), or the time is up. The ARM is sent afterwards in every case, so
// the vehicle itself says why it refuses.
void wait_until_armable(const VehicleLink& link, const Options& o, Clock::time_point start) {
  const double limit = *o.wait_ready_s;
  const auto end = start + seconds(limit);
  auto next_progress = Clock::now();
  for (;;) {
    const auto snap = link.snapshot();
    const auto& v = *snap.vehicle;
    if (v.armable() || v.arming() == pf::msg::ARMING_ARMED || v.arming() == pf::msg::ARMING_KILLED) return;
    const auto now = Clock::now();
    if (now >= end || pf::dds::StopSignal::requested()) return;
    if (now >= next_progress) {
      print(o, readiness_text(v, snap.controller, since(start), limit),
            readiness_json(v, snap.controller, since(start), limit));
      next_progress += kProgressPeriod;
    }
    link.wait_update(snap.updates, std::min(end, next_progress));
  }
}

ControlReport control(Action action, const Options& o) {
  ControlReport report;
  report.action = action;
  report.vehicle = o.vehicle;
  report.domain = o.domain;
  report.timeout_s = o.timeout_s;
  VehicleLink link(o.domain, o.vehicle, true);
  const auto start = Clock::now();
  if (action != Action::Kill) {
    // A vehicle that says nothing is not sent ARM or DISARM blind: its answer could not be told
    // from an earlier one. KILL goes out regardless.
    const double find_s = std::max(o.timeout_s, o.wait_ready_s.value_or(0.0));
    if (!link.wait_vehicle(start + seconds(find_s))) {
      report.interrupted = pf::dds::StopSignal::requested();
      report.timeout_s = find_s;
      return report;
    }
    if (action == Action::Arm && o.wait_ready_s) wait_until_armable(link, o, start);
  }
  if (pf::dds::StopSignal::requested()) {
    report.interrupted = true;
    report.latest = link.snapshot().vehicle;
    return report;
  }

  const auto deadline = Clock::now() + seconds(o.timeout_s);
  report.reader_matched = link.wait_control_readers(1, deadline);
  if (report.reader_matched && action != Action::Kill) settle_control_readers(link, deadline);
  const VehicleLink::Snapshot before = link.snapshot();
  const Judge judge(action, before.vehicle);
  report.latest = before.vehicle;
  int readers_sent_to = link.control_readers();
  report.sent = link.send(action, o.sender, true);
  const auto sent_at = Clock::now();
  const auto resend = action == Action::Disarm ? kResend : action == Action::Kill ? kKillResend : kFastResend;
  auto next_send = sent_at + resend;
  // arm: once the vehicle confirmed, the controller gets at least kControllerGraceS to confirm too.
  auto end = deadline;
  bool vehicle_confirmed = false;
  for (;;) {
    const auto snap = link.snapshot();
    const auto now = Clock::now();
    // Only statuses heard after sending can answer this control.
    if (snap.vehicle_count > before.vehicle_count) {
      report.latest = snap.vehicle;
      report.outcome = judge.judge(*snap.vehicle, since(sent_at));
      if (report.outcome == Outcome::Refused) break;
    }
    if (report.outcome == Outcome::Confirmed) {
      if (action != Action::Arm) break;
      if (!vehicle_confirmed) end = std::max(deadline, now + seconds(kControllerGraceS));
      vehicle_confirmed = true;
      report.controller_status = snap.controller;
      report.controller = controller_answer(snap.controller);
      if (report.controller == ControllerAnswer::Flying) break;
      // No controller status at all: a controller that publishes none (or none yet, without
      // poses) cannot be waited for; the vehicle's word stands.
      if (report.controller == ControllerAnswer::NotHeard && now >= end) break;
    }
    if (pf::dds::StopSignal::requested()) {
      report.interrupted = true;
      break;
    }
    if (now >= end) break;
    // The same request again (same seq): ARM, DISARM and KILL are idempotent for the vehicle and
    // the controller, and a reader that matched after the last send (the volatile topic gave it
    // nothing) gets it now: at once, not only at the next re-send.
    if (now >= next_send || link.control_readers() > readers_sent_to) {
      readers_sent_to = link.control_readers();
      report.sent = link.send(action, o.sender, false) || report.sent;
      next_send = now + resend;
    }
    link.wait_update(snap.updates, std::min(end, next_send));
  }
  // Answered already: a reader that matched since the last send (a recorder) still gets the
  // request, so the recording holds what the vehicle obeyed.
  if (report.sent && action != Action::Kill && link.control_readers() > readers_sent_to)
    link.send(action, o.sender, false);
  return report;
}

}  // namespace

int run_control(Action action, const Options& o) {
  const ControlReport report = control(action, o);
  print(o, report_text(report), report_json(report));
  return exit_code(report);
}

int run_status(const Options& o) {
  VehicleLink link(o.domain, o.vehicle, false);
  const auto start = Clock::now();
  if (!o.watch) {
    const bool heard = link.wait_vehicle(start + seconds(o.timeout_s));
    if (heard) {
      const auto grace_end = Clock::now() + kStatusControllerGrace;
      for (auto snap = link.snapshot();
           !snap.controller && Clock::now() < grace_end && !pf::dds::StopSignal::requested();
           snap = link.snapshot()) {
        link.wait_update(snap.updates, grace_end);
      }
    }
    const auto snap = link.snapshot();
    nlohmann::json json = status_json(o.vehicle, snap.vehicle, snap.controller);
    std::string text = status_text(o.vehicle, snap.vehicle, snap.controller);
    if (!heard) {
      const std::string missing = no_vehicle_text(o.vehicle, o.domain, o.timeout_s);
      json["message"] = missing;
      text += missing;
    }
    print(o, text, json);
    return heard ? 0 : 1;
  }
  std::string last_key;
  auto next_print = start;
  bool said_waiting = false;
  while (!pf::dds::StopSignal::requested()) {
    const auto snap = link.snapshot();
    const auto now = Clock::now();
    if (!snap.vehicle && !said_waiting && now >= start + seconds(o.timeout_s)) {
      print(o, "waiting for vehicle " + std::to_string(o.vehicle) + " on domain " + std::to_string(o.domain),
            {{"waiting", "vehicle"}, {"vehicle_id", o.vehicle}, {"domain", o.domain}});
      said_waiting = true;
    }
    const std::string key = watch_key(snap.vehicle, snap.controller);
    // A change is shown at once, a steady state once a second.
    if (snap.vehicle && (key != last_key || now >= next_print)) {
      print(o, status_text(o.vehicle, snap.vehicle, snap.controller) + "---",
            status_json(o.vehicle, snap.vehicle, snap.controller));
      last_key = key;
      next_print = now + kProgressPeriod;
    }
    link.wait_update(snap.updates, snap.vehicle ? next_print : now + kProgressPeriod);
  }
  return 0;
}

}  // namespace pf::vehicle_ctl
