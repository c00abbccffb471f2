#include "vehicle_ctl/vehicle_ctl.hpp"

#include <gtest/gtest.h>

#include <string>

#include "vehicle/vehicle.hpp"

using namespace pf::vehicle_ctl;

namespace {

constexpr uint64_t kMs = 1'000'000;

// The vehicle base as it runs in pf-plant, so the reasons below are its own words.
class QuietVehicle final : public pf::vehicle::Vehicle {
 public:
  using Vehicle::Vehicle;

 protected:
  void apply(const pf::vehicle::ActuatorSetpoint&) override {}
  void cut_motors() override {}
};

pf::vehicle::Command command(uint64_t stamp_ns, bool ready) {
  pf::vehicle::Command c;
  c.state_stamp_ns = stamp_ns;
  c.thrust = 4.0;
  c.controller_ready = ready;
  return c;
}

// What pf-plant would publish for this vehicle state.
pf::msg::VehicleStatus published(const pf::vehicle::Vehicle& v, uint64_t now_ns, uint32_t id = 1) {
  const auto s = v.status(now_ns);
  pf::msg::VehicleStatus m;
  m.vehicle_id(id);
  m.stamp_ns(now_ns);
  m.arming(static_cast<uint8_t>(s.arming));
  m.motors_on(s.motors_on);
  m.command_fresh(s.command_fresh);
  m.commands_late(s.commands_late);
  m.armable(s.armable);
  m.commands_accepted(s.commands_accepted);
  m.commands_refused(s.commands_refused);
  m.last_control_sender(s.last_control_sender);
  m.reason(s.reason);
  return m;
}

pf::msg::VehicleStatus status(uint8_t arming, const std::string& reason) {
  pf::msg::VehicleStatus m;
  m.vehicle_id(1);
  m.arming(arming);
  m.reason(reason);
  return m;
}

pf::msg::ControllerStatus controller(uint8_t mode, bool fresh, const std::string& reason) {
  pf::msg::ControllerStatus c;
  c.vehicle_id(1);
  c.mode(mode);
  c.inputs_fresh(fresh);
  c.mode_reason(reason);
  return c;
}

}  // namespace

TEST(VehicleCtlArguments, SubcommandsMapToTheIdlControls) {
  EXPECT_EQ(parse_action("arm"), Action::Arm);
  EXPECT_EQ(parse_action("disarm"), Action::Disarm);
  EXPECT_EQ(parse_action("kill"), Action::Kill);
  EXPECT_FALSE(parse_action("status"));
  EXPECT_FALSE(parse_action("ARM"));
  EXPECT_FALSE(parse_action(""));
  EXPECT_EQ(control_code(Action::Arm), pf::msg::CONTROL_ARM);
  EXPECT_EQ(control_code(Action::Disarm), pf::msg::CONTROL_DISARM);
  EXPECT_EQ(control_code(Action::Kill), pf::msg::CONTROL_KILL);
  EXPECT_EQ(wanted_arming(Action::Arm), pf::msg::ARMING_ARMED);
  EXPECT_EQ(wanted_arming(Action::Disarm), pf::msg::ARMING_DISARMED);
  EXPECT_EQ(wanted_arming(Action::Kill), pf::msg::ARMING_KILLED);
  // The vehicle base and the IDL agree on the numbers the tool relies on.
  EXPECT_EQ(static_cast<uint8_t>(pf::vehicle::ControlAction::Kill), pf::msg::CONTROL_KILL);
  EXPECT_EQ(static_cast<uint8_t>(pf::vehicle::Arming::Killed), pf::msg::ARMING_KILLED);
}

TEST(VehicleCtlArguments, DefaultSenderNamesTheUserOrThePid) {
  EXPECT_EQ(default_sender("alice", 42), "pf-vehicle-ctl@alice");
  EXPECT_EQ(default_sender(nullptr, 42), "pf-vehicle-ctl@pid-42");
  EXPECT_EQ(default_sender("", 42), "pf-vehicle-ctl@pid-42");
  EXPECT_EQ(default_sender(std::string(100, 'u').c_str(), 1).size(), 64u);
}

TEST(VehicleCtlJudge, RecognisesTheVehiclesOwnArmRefusals) {
  QuietVehicle v(pf::vehicle::SafetyConfig{});
  v.control(pf::vehicle::ControlAction::Arm, "op", 0);
  const std::string no_command = v.status(0).reason;
  EXPECT_TRUE(is_arm_refusal(no_command)) << no_command;
  EXPECT_NE(no_command.find("no command"), std::string::npos) << no_command;

  v.submit(command(10 * kMs, false), 10 * kMs);
  v.control(pf::vehicle::ControlAction::Arm, "op", 10 * kMs);
  const std::string not_ready = v.status(10 * kMs).reason;
  EXPECT_TRUE(is_arm_refusal(not_ready)) << not_ready;
  EXPECT_NE(not_ready.find("controller not ready"), std::string::npos) << not_ready;

  v.control(pf::vehicle::ControlAction::Arm, "op", 900 * kMs);
  const std::string stale = v.status(900 * kMs).reason;
  EXPECT_TRUE(is_arm_refusal(stale)) << stale;
  EXPECT_NE(stale.find("stale"), std::string::npos) << stale;

  // Refused commands and the other controls' reasons are not answers to an ARM.
  v.submit(command(0, true), 900 * kMs);
  EXPECT_FALSE(is_arm_refusal(v.status(900 * kMs).reason)) << v.status(900 * kMs).reason;
  v.control(pf::vehicle::ControlAction::Kill, "op", 900 * kMs);
  EXPECT_FALSE(is_arm_refusal(v.status(900 * kMs).reason));
  v.control(pf::vehicle::ControlAction::Disarm, "op", 900 * kMs);
  EXPECT_FALSE(is_arm_refusal(v.status(900 * kMs).reason));
}

TEST(VehicleCtlJudge, ArmIsConfirmedByArmedAndRefusedByANewRefusal) {
  const auto before = status(pf::msg::ARMING_DISARMED, "disarmed: waiting for ARM");
  const Judge judge(Action::Arm, before);
  EXPECT_EQ(judge.judge(before, 0.0), Outcome::Pending);
  EXPECT_EQ(judge.judge(status(pf::msg::ARMING_ARMED, "ARM from op: armed"), 0.0), Outcome::Confirmed);
  EXPECT_EQ(judge.judge(status(pf::msg::ARMING_DISARMED, "ARM from op refused: controller not ready"), 0.0),
            Outcome::Refused);
  EXPECT_EQ(judge.judge(status(pf::msg::ARMING_DISARMED, "refused a stale command: it answers ..."), 5.0),
            Outcome::Pending);
}

TEST(VehicleCtlJudge, ARefusalLikeTheOneBeforeCountsOnlyAfterTheGrace) {
  const auto before =
      status(pf::msg::ARMING_DISARMED, "ARM from op refused: no command from the controller yet");
  const Judge judge(Action::Arm, before);
  EXPECT_EQ(judge.judge(before, 0.0), Outcome::Pending);
  EXPECT_EQ(judge.judge(before, kRepeatedRefusalGraceS), Outcome::Refused);
  // Without a status before sending, any refusal is this ARM's.
  EXPECT_EQ(Judge(Action::Arm, std::nullopt).judge(before, 0.0), Outcome::Refused);
}

TEST(VehicleCtlJudge, DisarmAndKillAreNeverRefused) {
  const auto refused = status(pf::msg::ARMING_ARMED, "ARM from op refused: controller not ready");
  EXPECT_EQ(Judge(Action::Kill, std::nullopt).judge(refused, 10.0), Outcome::Pending);
  EXPECT_EQ(Judge(Action::Disarm, std::nullopt).judge(refused, 10.0), Outcome::Pending);
  EXPECT_EQ(Judge(Action::Kill, std::nullopt).judge(status(pf::msg::ARMING_KILLED, "KILL"), 0.0),
            Outcome::Confirmed);
  EXPECT_EQ(Judge(Action::Disarm, std::nullopt).judge(status(pf::msg::ARMING_DISARMED, "DISARM"), 0.0),
            Outcome::Confirmed);
  EXPECT_EQ(Judge(Action::Disarm, std::nullopt).judge(status(pf::msg::ARMING_KILLED, "KILL"), 0.0),
            Outcome::Pending);
}

TEST(VehicleCtlReport, ConfirmedPrintsTheStateAndExitsZero) {
  ControlReport r;
  r.sent = true;
  r.outcome = Outcome::Confirmed;
  for (const auto& [action, text] : {std::pair{Action::Arm, "armed"}, std::pair{Action::Disarm, "disarmed"},
                                     std::pair{Action::Kill, "killed"}}) {
    r.action = action;
    r.latest = status(wanted_arming(action), "x");
    EXPECT_EQ(report_text(r), text);
    EXPECT_EQ(exit_code(r), 0);
    EXPECT_TRUE(report_json(r)["ok"].get<bool>());
    EXPECT_EQ(report_json(r)["result"], text);
  }
}

TEST(VehicleCtlReport, RefusedArmPrintsTheVehiclesReason) {
  QuietVehicle v(pf::vehicle::SafetyConfig{});
  v.control(pf::vehicle::ControlAction::Kill, "op", 0);
  v.control(pf::vehicle::ControlAction::Arm, "op", 0);
  ControlReport r;
  r.sent = true;
  r.outcome = Judge(Action::Arm, std::nullopt).judge(published(v, 0), 0.0);
  r.latest = published(v, 0);
  ASSERT_EQ(r.outcome, Outcome::Refused);
  EXPECT_EQ(exit_code(r), 1);
  const std::string text = report_text(r);
  EXPECT_EQ(text.rfind("vehicle 1: ARM from op refused: killed", 0), 0u) << text;
  EXPECT_NE(text.find("DISARM"), std::string::npos) << text;
  EXPECT_EQ(text.find('\n'), std::string::npos) << "one line";
  const auto json = report_json(r);
  EXPECT_EQ(json["result"], "refused");
  EXPECT_EQ(json["status"]["arming"], "killed");
  EXPECT_EQ(json["message"], text);
}

TEST(VehicleCtlReport, NoVehicleAndUnconfirmedKillSayWhatHappened) {
  ControlReport r;
  r.action = Action::Arm;
  r.vehicle = 3;
  r.domain = 171;
  EXPECT_EQ(report_text(r), "no vehicle 3 on domain 171 (no pf/vehicle/status within 5 s)");
  EXPECT_EQ(report_json(r)["result"], "no-vehicle");
  EXPECT_EQ(exit_code(r), 1);

  r.action = Action::Kill;
  r.sent = true;
  r.reader_matched = true;
  r.timeout_s = 2.5;
  EXPECT_EQ(report_text(r),
            "KILL sent to vehicle 3 on domain 171 but not confirmed: no pf/vehicle/status within 2.5 s");
  EXPECT_EQ(report_json(r)["result"], "not-confirmed");
  EXPECT_TRUE(report_json(r)["sent"].get<bool>());
  r.reader_matched = false;
  EXPECT_NE(report_text(r).find("no reader of pf/vehicle/control"), std::string::npos);

  r.action = Action::Disarm;
  r.latest = status(pf::msg::ARMING_ARMED, "ARM from op: armed");
  EXPECT_EQ(report_text(r), "DISARM not confirmed within 2.5 s: vehicle 3 is armed: ARM from op: armed");
  EXPECT_EQ(report_json(r)["result"], "timeout");
  EXPECT_EQ(exit_code(r), 1);
}

TEST(VehicleCtlReport, AnArmedVehicleWithAnIdleControllerIsNotASuccess) {
  EXPECT_EQ(controller_answer(std::nullopt), ControllerAnswer::NotHeard);
  EXPECT_EQ(controller_answer(controller(pf::msg::MODE_FLYING, true, "")), ControllerAnswer::Flying);
  EXPECT_EQ(controller_answer(controller(pf::msg::MODE_FAILSAFE, true, "IMU lost")),
            ControllerAnswer::NotFlying);

  ControlReport r;
  r.sent = true;
  r.outcome = Outcome::Confirmed;
  r.latest = status(pf::msg::ARMING_ARMED, "ARM from op: armed");
  r.controller_status = controller(pf::msg::MODE_IDLE, true, "not armed");
  r.controller = controller_answer(r.controller_status);
  EXPECT_EQ(exit_code(r), 1);
  EXPECT_EQ(
      report_text(r),
      "vehicle 1 armed, but the controller did not take the ARM within 5 s: controller IDLE: not armed");
  EXPECT_EQ(report_json(r)["result"], "controller-not-flying");
  EXPECT_EQ(report_json(r)["controller"]["mode"], "IDLE");

  r.controller_status = controller(pf::msg::MODE_FLYING, true, "");
  r.controller = controller_answer(r.controller_status);
  EXPECT_EQ(exit_code(r), 0);
  EXPECT_EQ(report_text(r), "armed");
  // No controller status heard: the vehicle's word stands.
  r.controller_status.reset();
  r.controller = ControllerAnswer::NotHeard;
  EXPECT_EQ(exit_code(r), 0);
  // Only ARM waits for the controller.
  r.action = Action::Kill;
  r.latest = status(pf::msg::ARMING_KILLED, "KILL");
  r.controller_status = controller(pf::msg::MODE_FLYING, true, "");
  r.controller = ControllerAnswer::NotFlying;
  EXPECT_EQ(exit_code(r), 0);
}

TEST(VehicleCtlReadiness, SaysWhatIsMissing) {
  QuietVehicle v(pf::vehicle::SafetyConfig{});
  const std::string no_command = readiness_text(published(v, 0), std::nullopt, 2.0, 30.0);
  EXPECT_NE(no_command.find("(2 s of 30 s)"), std::string::npos) << no_command;
  EXPECT_NE(no_command.find("no fresh command from the controller"), std::string::npos) << no_command;
  EXPECT_NE(no_command.find("vehicle says: disarmed: waiting for ARM"), std::string::npos) << no_command;

  v.submit(command(10 * kMs, false), 10 * kMs);
  const auto c = controller(pf::msg::MODE_IDLE, false, "not armed");
  const std::string not_ready = readiness_text(published(v, 10 * kMs), c, 3.0, 30.0);
  EXPECT_NE(not_ready.find("not all fresh"), std::string::npos) << not_ready;
  EXPECT_NE(not_ready.find("controller IDLE: not armed"), std::string::npos) << not_ready;
  const auto json = readiness_json(published(v, 10 * kMs), c, 3.0, 30.0);
  EXPECT_EQ(json["waiting"], "armable");
  EXPECT_EQ(json["controller"]["mode"], "IDLE");

  v.control(pf::vehicle::ControlAction::Kill, "op", 10 * kMs);
  EXPECT_NE(readiness_text(published(v, 10 * kMs), c, 3.0, 30.0).find("DISARM"), std::string::npos);
}

TEST(VehicleCtlStatus, PrintsBothStatusesOrSaysWhichIsMissing) {
  QuietVehicle v(pf::vehicle::SafetyConfig{});
  v.submit(command(10 * kMs, true), 10 * kMs);
  ASSERT_TRUE(v.control(pf::vehicle::ControlAction::Arm, "pf-launch", 10 * kMs).accepted);
  v.submit(command(12 * kMs, true), 12 * kMs);
  const auto s = published(v, 12 * kMs);
  const auto c = controller(pf::msg::MODE_FLYING, true, "");
  const std::string text = status_text(1, s, c);
  for (const std::string part : {"vehicle 1: armed, motors on, commands fresh yes, late no, armable no",
                                 "reason: armed: applying commands", "last control from: pf-launch",
                                 "1 accepted, 1 refused", "controller: FLYING, inputs fresh yes"}) {
    EXPECT_NE(text.find(part), std::string::npos) << part << " in\n" << text;
  }
  EXPECT_NE(status_text(1, s, std::nullopt).find("controller: no pf/controller/status heard"),
            std::string::npos);
  EXPECT_NE(status_text(2, std::nullopt, c).find("vehicle 2: no pf/vehicle/status heard"), std::string::npos);

  const auto json = status_json(1, s, c);
  EXPECT_EQ(json["vehicle"]["arming"], "armed");
  EXPECT_EQ(json["vehicle"]["arming_code"], 1);
  EXPECT_TRUE(json["vehicle"]["motors_on"].get<bool>());
  EXPECT_EQ(json["vehicle"]["last_control_sender"], "pf-launch");
  EXPECT_FALSE(json["vehicle"]["commands_late"].get<bool>());
  EXPECT_EQ(json["controller"]["mode"], "FLYING");
  EXPECT_TRUE(status_json(1, s, std::nullopt)["controller"].is_null());
  EXPECT_EQ(json.dump().find('\n'), std::string::npos) << "one line per object";
}

TEST(VehicleCtlStatus, SaysWhenCommandsAreLateBeforeTheCut) {
  pf::vehicle::SafetyConfig safety;
  safety.command_late_s = 0.005;
  QuietVehicle v(safety);
  v.submit(command(10 * kMs, true), 10 * kMs);
  ASSERT_TRUE(v.control(pf::vehicle::ControlAction::Arm, "op", 10 * kMs).accepted);
  v.submit(command(12 * kMs, true), 12 * kMs);
  v.tick(20 * kMs);  // 8 ms without a command: late, not yet stale (50 ms)
  const auto s = published(v, 20 * kMs);
  ASSERT_TRUE(s.commands_late());
  const std::string text = status_text(1, s, std::nullopt);
  EXPECT_NE(text.find("motors on, commands fresh yes, late yes"), std::string::npos) << text;
  EXPECT_TRUE(status_json(1, s, std::nullopt)["vehicle"]["commands_late"].get<bool>());
}

TEST(VehicleCtlStatus, WatchReprintsOnStateChangesNotOnCounters) {
  auto a = status(pf::msg::ARMING_ARMED, "armed: applying commands");
  auto b = a;
  b.stamp_ns(a.stamp_ns() + 100 * kMs);
  b.commands_accepted(a.commands_accepted() + 50);
  EXPECT_EQ(watch_key(a, std::nullopt), watch_key(b, std::nullopt));
  b.arming(pf::msg::ARMING_KILLED);
  EXPECT_NE(watch_key(a, std::nullopt), watch_key(b, std::nullopt));
  b = a;
  b.reason("commands stale");
  EXPECT_NE(watch_key(a, std::nullopt), watch_key(b, std::nullopt));
  // Commands late is the early warning before the stale cut: worth a line of its own.
  b = a;
  b.commands_late(true);
  EXPECT_NE(watch_key(a, std::nullopt), watch_key(b, std::nullopt));
  EXPECT_NE(watch_key(a, controller(pf::msg::MODE_IDLE, true, "")),
            watch_key(a, controller(pf::msg::MODE_FLYING, true, "")));
}
