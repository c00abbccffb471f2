#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "plot/flight_plots.hpp"
#include "scoped_env.hpp"
#include "synthetic_flight.hpp"

namespace pf::plot {
namespace {

using test::ScratchDir;

std::string plot_error(const std::filesystem::path& csv, const std::filesystem::path& out) {
  try {
    write_flight_plots(csv, out, PlotOptions{});
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  ADD_FAILURE() << "write_flight_plots did not throw";
  return {};
}

TEST(GnuplotErrors, MissingGnuplotIsReportedAndScriptsAreKept) {
  ScratchDir dir;
  write_synthetic_flight(dir.path() / "flight.csv", test::SyntheticFlight{});
  std::filesystem::create_directories(dir.path() / "empty_bin");
  const pf::test::ScopedEnv path("PATH", (dir.path() / "empty_bin").string());

  EXPECT_FALSE(gnuplot_available());
  const std::string message = plot_error(dir.path() / "flight.csv", dir.path() / "out");
  EXPECT_NE(message.find("gnuplot not found"), std::string::npos) << message;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "fig5_attitude.gp"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "flight_plot_data.dat"));
}

TEST(GnuplotErrors, FailingGnuplotReportsItsErrorLine) {
  ScratchDir dir;
  write_synthetic_flight(dir.path() / "flight.csv", test::SyntheticFlight{});
  const auto bin = dir.path() / "fake_bin";
  std::filesystem::create_directories(bin);
  {
    // Mimics gnuplot's error layout: blank line and caret before the message proper.
    std::ofstream fake(bin / "gnuplot");
    fake << "#!/bin/sh\n"
            "echo '' >&2\n"
            "echo '          ^' >&2\n"
            "echo \"\\\"$1\\\" line 7: fake failure for the test\" >&2\n"
            "exit 3\n";
  }
  ASSERT_EQ(::chmod((bin / "gnuplot").c_str(), 0755), 0);
  const pf::test::ScopedEnv path("PATH", bin.string());

  ASSERT_TRUE(gnuplot_available());
  const std::string message = plot_error(dir.path() / "flight.csv", dir.path() / "out");
  EXPECT_NE(message.find("\"fig3_trajectory.gp\" line 7: fake failure for the test"), std::string::npos)
      << message;
  EXPECT_NE(message.find("exit code 3"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "must be one line: " << message;
}

}  // namespace
}  // namespace pf::plot
