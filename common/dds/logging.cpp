#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "dds/app.hpp"
#include "dds/log_rate_limit.hpp"
#include "dds/realtime_scheduling.hpp"
#include "dds/shm_startup_warning.hpp"

namespace pf::dds {
namespace {

using eprosima::fastdds::dds::Log;

spdlog::level::level_enum parse_level(const std::string& level) {
  if (level == "trace") return spdlog::level::trace;
  if (level == "debug") return spdlog::level::debug;
  if (level == "info") return spdlog::level::info;
  if (level == "warn") return spdlog::level::warn;
  if (level == "error") return spdlog::level::err;
  throw std::invalid_argument("unknown log level '" + level + "' (trace|debug|info|warn|error)");
}

// Runs on Fast DDS's logging thread; the logger is captured so it outlives spdlog's registry.
class SpdlogConsumer final : public eprosima::fastdds::dds::LogConsumer {
 public:
  explicit SpdlogConsumer(std::shared_ptr<spdlog::logger> logger) : logger_(std::move(logger)) {}

  void Consume(const Log::Entry& entry) override {
    std::string message = entry.message;
    std::replace(message.begin(), message.end(), '\n', ' ');  // one event, one line
    const char* category = entry.context.category ? entry.context.category : "";
    const bool benign =
        entry.kind == Log::Kind::Warning && is_expected_shm_startup_warning(category, message);
    const bool handshake = entry.kind == Log::Kind::Warning && is_key_exchange_race(category, message);
    // Keyed by kind and category: one chatty category (RTPS_MSG_IN under a flood of bad
    // datagrams) cannot silence the others.
    const auto decision =
        limiter_.admit(std::to_string(static_cast<int>(entry.kind)) + category, LogRateLimiter::Clock::now());
    if (!decision.log) return;
    const std::string suppressed = decision.suppressed_before == 0
                                       ? std::string()
                                       : " (" + std::to_string(decision.suppressed_before) + " more of [" +
                                             category + "] not logged before it)";
    if (handshake) {
      logger_->debug("fastdds [{}] {} (encrypted data before the key exchange with its sender ended){}",
                     category, message, suppressed);
      return;
    }
    logger_->log(
        benign ? spdlog::level::debug : to_spdlog(entry.kind), "fastdds [{}] {}{}{}", category, message,
        benign ? " (the segment's start-up buffer being reclaimed, expected once per participant)" : "",
        suppressed);
  }

 private:
  // With DDS-Security, a remote's first encrypted samples can arrive before its keys, which the
  // same handshake sends; Fast DDS drops them (reliable ones are re-sent) and warns once per
  // message. Every secure start-up does it, so it is not worth a warning.
  static bool is_key_exchange_race(std::string_view category, std::string_view message) {
    return category == "SECURITY_CRYPTO" && message.find("No key material yet") != std::string_view::npos;
  }

  static spdlog::level::level_enum to_spdlog(Log::Kind kind) {
    switch (kind) {
      case Log::Kind::Error:
        return spdlog::level::err;
      case Log::Kind::Warning:
        return spdlog::level::warn;
      default:
        return spdlog::level::debug;
    }
  }

  std::shared_ptr<spdlog::logger> logger_;
  // Consume() runs on Fast DDS's one logging thread: no lock needed.
  LogRateLimiter limiter_{20, std::chrono::seconds(10)};
};

}  // namespace

void setup_logging(const std::string& process_name, const std::string& level) {
  const auto spd_level = parse_level(level);
  auto logger =
      std::make_shared<spdlog::logger>(process_name, std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e %n[%P] %^%l%$: %v");
  logger->set_level(spd_level);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);

  Log::ClearConsumers();
  Log::RegisterConsumer(std::make_unique<SpdlogConsumer>(logger));
  // Fast DDS info messages exist only in its debug builds; warnings are worth seeing always.
  Log::SetVerbosity(spd_level <= spdlog::level::debug ? Log::Kind::Info : Log::Kind::Warning);
  // Every service calls this first, before it creates a participant: the moment at which the
  // policy still reaches every thread.
  apply_realtime(realtime_request_from_env());
}

}  // namespace pf::dds
