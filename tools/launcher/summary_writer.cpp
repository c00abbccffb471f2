#include "summary_writer.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "child_process.hpp"

namespace pf::launch {
namespace {

nlohmann::json optional_int(const std::optional<int>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json run_json(const RunRecord& run) {
  nlohmann::json out;
  out["pid"] = run.pid;
  out["exit_code"] = optional_int(run.exit_code);
  out["signal"] = optional_int(run.signal);
  out["signal_name"] = run.signal ? nlohmann::json(signal_name(*run.signal)) : nlohmann::json(nullptr);
  out["stopped_by_launcher"] = run.stopped_by_launcher;
  out["killed_after_timeout"] = run.killed_after_timeout;
  out["cpu_user_s"] = run.cpu_user_s;
  out["cpu_system_s"] = run.cpu_system_s;
  out["max_rss_kib"] = run.max_rss_kib;
  return out;
}

}  // namespace

std::string summary_json(const SummaryContext& context, const SupervisorResult& result) {
  nlohmann::json root;
  root["launch"] = context.launch_name;
  root["launch_file"] = context.launch_file;
  root["run_dir"] = context.run_dir;
  root["exit_status"] = result.exit_status;
  root["stop_reason"] = result.stop_reason;
  root["failures"] = result.failures;
  nlohmann::json processes = nlohmann::json::array();
  for (const auto& process : result.processes) {
    nlohmann::json entry;
    entry["name"] = process.name;
    entry["required"] = process.required;
    entry["log"] = process.log_path;
    nlohmann::json pids = nlohmann::json::array();
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& run : process.runs) {
      pids.push_back(run.pid);
      runs.push_back(run_json(run));
    }
    entry["pids"] = pids;
    entry["runs"] = runs;
    entry["respawns"] = process.runs.empty() ? 0 : static_cast<int>(process.runs.size()) - 1;
    // The last run decides the headline fields; earlier runs stay visible in "runs".
    const RunRecord last = process.runs.empty() ? RunRecord{} : process.runs.back();
    entry["started"] = !process.runs.empty();
    entry["exit_code"] = optional_int(last.exit_code);
    entry["signal"] = optional_int(last.signal);
    entry["stopped_by_launcher"] = last.stopped_by_launcher;
    entry["failed"] = process.failed;
    entry["failure"] = process.failure;
    processes.push_back(entry);
  }
  root["processes"] = processes;
  return root.dump(2) + "\n";
}

void write_summary(const std::string& path, const SummaryContext& context, const SupervisorResult& result) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << summary_json(context, result);
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temporary);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename to " + path);
}

}  // namespace pf::launch
