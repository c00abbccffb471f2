#include <spdlog/spdlog.h>

#include <exception>

#include "dds/app.hpp"
#include "dds/screened_transport.hpp"

namespace pf::dds {

int guarded_main(const std::string& process_name, const std::function<int()>& body) {
  try {
    StopSignal::install();
    const int rc = body();
    // Once per process, whatever number of participants it had.
    log_screen_summary();
    return rc;
  } catch (const std::exception& e) {
    spdlog::error("{}: error: {}", process_name, e.what());
  } catch (...) {
    spdlog::error("{}: error: unknown exception", process_name);
  }
  log_screen_summary();
  spdlog::default_logger()->flush();
  return 1;
}

}  // namespace pf::dds
