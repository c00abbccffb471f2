#include "dds/app.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <fastdds/dds/log/Log.hpp>
#include <sstream>
#include <stdexcept>

namespace pf::dds::test {
namespace {

int parse(CommonOptions& options, std::vector<std::string> args) {
  CLI::App app{"pf-test"};
  add_common_options(app, options);
  std::reverse(args.begin(), args.end());  // CLI11 takes the vector reversed
  try {
    app.parse(args);
    return 0;
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code();
  }
}

TEST(CommonOptions, ParsesEveryOption) {
  CommonOptions options;
  ASSERT_EQ(
      parse(options, {"--config", "cfg.yaml", "--domain", "232", "--vehicle", "3", "--log-level", "debug"}),
      0);
  EXPECT_EQ(options.config_path, "cfg.yaml");
  EXPECT_EQ(options.domain, 232u);
  EXPECT_EQ(options.vehicle, 3u);
  EXPECT_EQ(options.log_level, "debug");
}

TEST(CommonOptions, DefaultsWithoutArguments) {
  CommonOptions options;
  ASSERT_EQ(parse(options, {}), 0);
  EXPECT_EQ(options.domain, 0u);
  EXPECT_EQ(options.vehicle, 1u);
  EXPECT_EQ(options.log_level, "info");
}

TEST(CommonOptions, RejectsBadValues) {
  CommonOptions options;
  EXPECT_NE(parse(options, {"--domain", "233"}), 0);
  EXPECT_NE(parse(options, {"--domain", "-1"}), 0);
  EXPECT_NE(parse(options, {"--log-level", "verbose"}), 0);
  EXPECT_NE(parse(options, {"--vehicle", "abc"}), 0);
}

TEST(Logging, UnknownLevelThrows) { EXPECT_THROW(setup_logging("pf-test", "loud"), std::invalid_argument); }

// The default logger's messages, bare, for as long as this lives.
class CapturedLog {
 public:
  CapturedLog() : previous_(spdlog::default_logger()) {
    auto logger =
        std::make_shared<spdlog::logger>("capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(text_));
    logger->set_pattern("%v");
    spdlog::set_default_logger(logger);
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::shared_ptr<spdlog::logger> previous_;
};

TEST(GuardedMain, ExceptionBecomesOneLineAndExitCodeOne) {
  CapturedLog captured;

  const int code =
      guarded_main("pf-test", []() -> int { throw std::runtime_error("config.yaml: key 'rate' missing"); });
  const int ok = guarded_main("pf-test", [] { return 7; });

  EXPECT_EQ(code, 1);
  EXPECT_EQ(ok, 7);
  EXPECT_EQ(captured.text(), "pf-test: error: config.yaml: key 'rate' missing\n");
}

// A loop's error is said before the body's objects (its DDS entities, in a service) are destroyed,
// and only once.
TEST(GuardedMain, ALoopsErrorIsSaidBeforeTheBodysObjectsGoAndOnlyOnce) {
  CapturedLog captured;
  struct SaysWhenDestroyed {
    ~SaysWhenDestroyed() { spdlog::info("entities deleted"); }
  };

  const int code = guarded_main("pf-test", [] {
    SaysWhenDestroyed entities;
    return run_loop("pf-test", []() -> int { throw std::runtime_error("no answer for step 7"); });
  });
  const int ok = guarded_main("pf-test", [] { return run_loop("pf-test", [] { return 3; }); });

  EXPECT_EQ(code, 1);
  EXPECT_EQ(ok, 3);
  EXPECT_EQ(captured.text(), "pf-test: error: no answer for step 7\nentities deleted\n");
}

}  // namespace
}  // namespace pf::dds::test

namespace pf::dds::test {
namespace {

// Fast DDS's own log must come out through spdlog, with the process name, as one line.
TEST(Logging, FastDdsLogIsForwardedToSpdlog) {
  EXPECT_EXIT(
      {
        setup_logging("pf-log-test", "info");
        EPROSIMA_LOG_WARNING(PF_TEST, "forwarded warning");
        eprosima::fastdds::dds::Log::Flush();
        spdlog::default_logger()->flush();
        std::exit(0);
      },
      ::testing::ExitedWithCode(0),
      "pf-log-test\\[[0-9]+\\] warning: fastdds \\[PF_TEST\\] forwarded warning");
}

}  // namespace
}  // namespace pf::dds::test
