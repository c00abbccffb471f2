// RUN_DIR/summary.json: what ran, with which PIDs, and how each run ended.
#pragma once

#include <string>

#include "supervisor.hpp"

namespace pf::launch {

struct SummaryContext {
  std::string launch_name;
  std::string launch_file;
  std::string run_dir;
};

std::string summary_json(const SummaryContext& context, const SupervisorResult& result);

// Writes via a temporary file and rename so readers never see half a summary. Throws on I/O failure.
void write_summary(const std::string& path, const SummaryContext& context, const SupervisorResult& result);

}  // namespace pf::launch
