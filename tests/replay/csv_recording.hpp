#pragma once
// Until pf-logger writes RUN_DIR/recording.mcap, the replay test rebuilds the recording from the
// logger's CSV files (doubles are printed with %.17g, so they round-trip exactly).
#include <filesystem>

namespace pf::replay_test {

// Writes `out` from LOGGER_DIR/pf_setpoint.csv, pf_mocap_pose.csv, pf_vehicle_imu.csv,
// pf_lockstep_clock.csv and pf_lockstep_ack.csv, one channel per topic, messages in row order. Throws on a
// missing file or a malformed row (naming file and line).
void mcap_from_logger_csv(const std::filesystem::path& logger_dir, const std::filesystem::path& out);

}  // namespace pf::replay_test
