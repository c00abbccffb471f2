#pragma once
// The `sim` backend: a seeded measurement model over the plant's truth topic. In lockstep it is a
// lockstep sensor: it answers every sensing phase with how many poses it has published.
#include <optional>
#include <variant>
#include <vector>

#include "dds/app.hpp"
#include "mocap/mocap_backend.hpp"
#include "mocap/mocap_config.hpp"
#include "sim/delay_line.hpp"
#include "sim/frame_nap.hpp"
#include "sim/frame_schedule.hpp"
#include "sim/measurement.hpp"
#include "support/fault.hpp"
#include "support/inline_dispatch.hpp"

namespace pf::mocap {

class SimBackend final : public MocapBackend {
 public:
  SimBackend(dds::Participant& participant, const MocapConfig& config, uint32_t vehicle, uint64_t period_ns);
  ~SimBackend() override { dispatch_.close(); }
  const char* name() const override { return "sim"; }
  int run(PoseSink& sink) override;

 private:
  static constexpr uint64_t kNoStep = UINT64_MAX;
  void on_truth_sample(const pf::msg::SimTruth& truth);
  void on_clock(const pf::msg::LockstepClock& clock);
  void answer_pending_sense();
  void volunteer(const pf::msg::SimTruth& truth);
  void on_truth(const pf::msg::SimTruth& truth, PoseSink& sink);
  void ack(uint64_t step, uint64_t stamp_ns, uint64_t published);
  std::chrono::nanoseconds nap_after(const pf::msg::SimTruth& truth);

  MocapConfig config_;
  uint32_t vehicle_;
  uint64_t period_ns_;
  uint64_t latency_steps_ = 0;
  sim::MocapMeasurementModel model_;
  sim::UniformNoise dropout_rng_;
  service::InlineDispatch dispatch_;
  PoseSink* sink_ = nullptr;                                                    // set while run() runs
  std::vector<std::variant<pf::msg::SimTruth, pf::msg::LockstepClock>> early_;  // before run()
  uint64_t pending_sense_ = kNoStep;  // a sensing phase whose truth sample has not arrived yet
  uint64_t pending_stamp_ = 0;
  uint64_t acked_step_ = kNoStep;
  uint64_t acked_stamp_ = 0;
  uint64_t declared_next_ns_ = 0;  // the lookahead of the last ack
  uint32_t promise_frames_ = 0;    // frames each volunteered ack promises (0: each frame is acked)
  uint32_t frames_since_ack_ = 0;  // of the promise in force
  bool lookahead_ = false;         // as the last clock said: then this sensor volunteers
  dds::Reader<pf::msg::SimTruth> truth_reader_;
  dds::Reader<pf::msg::LockstepClock> clock_reader_;
  dds::Writer<pf::msg::LockstepAck> ack_writer_;
  sim::DelayLine<pf::msg::SimTruth> history_;  // for latency: the truth samples not yet reported
  uint64_t last_truth_step_ = UINT64_MAX;
  uint64_t frame_ = 0;
  sim::FrameSchedule frames_;
  sim::FrameNap nap_{std::chrono::milliseconds(50)};
  service::Fault fault_;
  bool fault_logged_ = false;
  std::optional<MocapSample> frozen_;
};

}  // namespace pf::mocap
