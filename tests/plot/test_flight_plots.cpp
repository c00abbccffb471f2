#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

#include "plot/flight_plots.hpp"
#include "synthetic_flight.hpp"

namespace pf::plot {
namespace {

using test::ScratchDir;

// 1-based columns of flight_plot_data.dat, as documented in its header comment.
constexpr std::size_t kDataT = 0, kDataPx = 1, kDataRx = 17, kDataRdx = 20;
constexpr std::size_t kDataColumnCount = 23;

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FlightPlots, WritesFourPngFigures) {
  ASSERT_TRUE(gnuplot_available()) << "gnuplot (gnuplot-nox) is a build dependency";
  ScratchDir dir;
  write_synthetic_flight(dir.path() / "flight.csv", test::SyntheticFlight{});
  const auto out = dir.path() / "nested" / "plots";  // must be created

  const auto pngs =
      write_flight_plots(dir.path() / "flight.csv", out, PlotOptions{"synthetic square"});

  const std::vector<std::string> expected = {"fig3_trajectory.png", "fig4_controls.png",
                                             "fig5_attitude.png", "fig6_position.png"};
  ASSERT_EQ(pngs.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(pngs[i], out / expected[i]);
    ASSERT_TRUE(std::filesystem::exists(pngs[i])) << pngs[i];
    EXPECT_GT(std::filesystem::file_size(pngs[i]), 1024u) << pngs[i];
    EXPECT_TRUE(test::starts_with_png_signature(pngs[i])) << pngs[i];
    auto script = pngs[i];
    script.replace_extension(".gp");
    EXPECT_TRUE(std::filesystem::exists(script)) << script;
    EXPECT_NE(read_text(script).find("synthetic square"), std::string::npos) << script;
  }
  EXPECT_NE(read_text(out / "fig6_position.gp").find("measured"), std::string::npos);
}

TEST(FlightPlots, MeasuredPositionOmittedWhenIdenticalToTrue) {
  ASSERT_TRUE(gnuplot_available());
  ScratchDir dir;
  test::SyntheticFlight flight;
  flight.measurement_noise = false;
  write_synthetic_flight(dir.path() / "flight.csv", flight);
  write_flight_plots(dir.path() / "flight.csv", dir.path() / "out", PlotOptions{});
  EXPECT_EQ(read_text(dir.path() / "out" / "fig6_position.gp").find("measured"), std::string::npos);
  EXPECT_EQ(read_text(dir.path() / "out" / "fig3_trajectory.gp").find("measured"),
            std::string::npos);
}

TEST(FlightPlots, ShortFlightKeepsEveryRow) {
  ASSERT_TRUE(gnuplot_available());
  ScratchDir dir;
  write_synthetic_flight(dir.path() / "flight.csv", test::SyntheticFlight{});
  write_flight_plots(dir.path() / "flight.csv", dir.path() / "out", PlotOptions{});
  const auto rows = test::read_data_rows(dir.path() / "out" / "flight_plot_data.dat");
  ASSERT_EQ(rows.size(), 400u);
  EXPECT_EQ(rows.front().size(), kDataColumnCount);
}

TEST(FlightPlots, LongFlightIsDownsampledKeepingBothEnds) {
  ASSERT_TRUE(gnuplot_available());
  ScratchDir dir;
  test::SyntheticFlight flight;
  flight.rows = 20001;
  write_synthetic_flight(dir.path() / "flight.csv", flight);
  write_flight_plots(dir.path() / "flight.csv", dir.path() / "out", PlotOptions{});
  const auto rows = test::read_data_rows(dir.path() / "out" / "flight_plot_data.dat");
  EXPECT_LE(rows.size(), 5001u);
  EXPECT_GE(rows.size(), 2500u);
  EXPECT_DOUBLE_EQ(rows.front()[kDataT], 0.0);
  EXPECT_NEAR(rows.back()[kDataT], flight.duration_s, 1e-9);
}

TEST(FlightPlots, ColumnsAreFoundByNameAndExtrasIgnored) {
  ASSERT_TRUE(gnuplot_available());
  ScratchDir dir;
  write_synthetic_flight(dir.path() / "standard.csv", test::SyntheticFlight{});
  auto shuffled = test::standard_columns();
  std::reverse(shuffled.begin(), shuffled.end());
  shuffled.insert(shuffled.begin() + 3, "phase");  // holds text: must not be parsed
  test::SyntheticFlight reordered;
  reordered.columns = shuffled;
  write_synthetic_flight(dir.path() / "reordered.csv", reordered);

  write_flight_plots(dir.path() / "standard.csv", dir.path() / "a", PlotOptions{});
  write_flight_plots(dir.path() / "reordered.csv", dir.path() / "b", PlotOptions{});
  const auto a = test::read_data_rows(dir.path() / "a" / "flight_plot_data.dat");
  const auto b = test::read_data_rows(dir.path() / "b" / "flight_plot_data.dat");
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a, b);
  EXPECT_GT(a.back()[kDataPx], 0.0);  // sanity: px is the lagging x position, not t or zero
  EXPECT_LT(a.back()[kDataPx], 0.5);
}

TEST(FlightPlots, AttitudeColumnsAreShortWayRotationVectorsAndNanRowsPlot) {
  ASSERT_TRUE(gnuplot_available());
  ScratchDir dir;
  // Hand-written flight: q = 90 deg about x, q_d the same attitude stored as -q; the last row
  // is a diverged sample (NaN) that must not stop the plot.
  std::ofstream csv(dir.path() / "flight.csv");
  csv << "t,px,py,pz,mx,my,mz,pdx,pdy,pdz,qw,qx,qy,qz,qdw,qdx,qdy,qdz,fux,fuy,fuz,fth,taux,"
         "tauy,tauz\n";
  const std::string h = "0.70710678118654752";
  for (int i = 0; i < 3; ++i) {
    csv << i * 0.1 << ",0,0," << i * 0.1 << ",0,0," << i * 0.1 << ",0,0,1," << h << "," << h
        << ",0,0,-" << h << ",-" << h << ",0,0,0,0,4.2,4.2,0,0,0\n";
  }
  csv << "0.3,nan,0,0,0,0,0,0,0,1,nan,nan,nan,nan,1,0,0,0,0,0,4.2,4.2,0,0,0\n";
  csv.close();

  write_flight_plots(dir.path() / "flight.csv", dir.path() / "out", PlotOptions{});
  const auto rows = test::read_data_rows(dir.path() / "out" / "flight_plot_data.dat");
  ASSERT_EQ(rows.size(), 4u);
  // The data file keeps 9 significant digits: plenty for a figure.
  EXPECT_NEAR(rows[0][kDataRx], std::numbers::pi / 2.0, 1e-8);
  EXPECT_NEAR(rows[0][kDataRdx], std::numbers::pi / 2.0, 1e-8);
  EXPECT_TRUE(std::isnan(rows[3][kDataPx]));
  EXPECT_TRUE(std::isnan(rows[3][kDataRx]));
  EXPECT_DOUBLE_EQ(rows[3][kDataRdx], 0.0);
}

TEST(FlightPlots, FlatAndUndefinedPanelsGetPinnedRanges) {
  ASSERT_TRUE(gnuplot_available());
  ScratchDir dir;
  // Zero yaw throughout (autoscale would magnify round-off) and torques never finite (a flight
  // that diverged at once): gnuplot must still draw every figure.
  std::ofstream csv(dir.path() / "flight.csv");
  csv << "t,px,py,pz,mx,my,mz,pdx,pdy,pdz,qw,qx,qy,qz,qdw,qdx,qdy,qdz,fux,fuy,fuz,fth,taux,"
         "tauy,tauz\n";
  for (int i = 0; i < 50; ++i) {
    const double roll = 0.01 * i;
    csv << i * 0.02 << ",0,0," << 0.02 * i << ",0,0," << 0.02 * i << ",0,0,1," << std::cos(roll / 2)
        << "," << std::sin(roll / 2) << ",0,0,1,0,0,0,0,0,4.2,4.2,nan,nan,nan\n";
  }
  csv.close();

  const auto pngs = write_flight_plots(dir.path() / "flight.csv", dir.path() / "out", PlotOptions{});
  ASSERT_EQ(pngs.size(), 4u);
  for (const auto& png : pngs) EXPECT_TRUE(test::starts_with_png_signature(png)) << png;
  EXPECT_NE(read_text(dir.path() / "out" / "fig4_controls.gp").find("set yrange [-1:1]"),
            std::string::npos);
  EXPECT_NE(read_text(dir.path() / "out" / "fig5_attitude.gp").find("set yrange [-0.5:0.5]"),
            std::string::npos);
}

}  // namespace
}  // namespace pf::plot
