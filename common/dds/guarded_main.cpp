#include <spdlog/spdlog.h>

#include <exception>

#include "dds/app.hpp"
#include "dds/screened_transport.hpp"

namespace pf::dds {
namespace {

// Thrown by run_loop once it has logged the error, so that guarded_main does not log it twice.
struct AlreadyReported {};

}  // namespace

int run_loop(const std::string& process_name, const std::function<int()>& loop) {
  try {
    return loop();
  } catch (const std::exception& e) {
    spdlog::error("{}: error: {}", process_name, e.what());
  } catch (...) {
    spdlog::error("{}: error: unknown exception", process_name);
  }
  spdlog::default_logger()->flush();
  throw AlreadyReported{};
}

int guarded_main(const std::string& process_name, const std::function<int()>& body) {
  try {
    StopSignal::install();
    const int rc = body();
    // Once per process, whatever number of participants it had.
    log_screen_summary();
    return rc;
  } catch (const AlreadyReported&) {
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
