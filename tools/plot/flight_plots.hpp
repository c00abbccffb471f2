#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace pf::plot {

struct PlotOptions {
  // Shown on every figure, e.g. "paper profile, 4000/4000 Hz, noise none". Empty: CSV file name.
  std::string title;
};

// Reads a flight CSV (header line of column names, comma-separated numbers; columns found by
// name, extra columns ignored) and writes fig3_trajectory.png, fig4_controls.png,
// fig5_attitude.png and fig6_position.png into out_dir (created if missing), together with the
// gnuplot scripts (*.gp) and the derived data file they plot, so users can tweak and re-run.
// Needed columns: t px py pz mx my mz pdx pdy pdz qw qx qy qz qdw qdx qdy qdz
//                 fux fuy fuz fth taux tauy tauz.
// Returns the written PNG paths. Throws std::runtime_error with a one-line reason if the CSV
// cannot be read or lacks a column, if gnuplot is missing, or if gnuplot fails.
std::vector<std::filesystem::path> write_flight_plots(const std::filesystem::path& csv,
                                                      const std::filesystem::path& out_dir,
                                                      const PlotOptions& options);

// True if an executable named "gnuplot" is on PATH.
bool gnuplot_available();

// 2 ln q: the rotation vector (axis * angle, rad) of quaternion (w, x, y, z). q and -q give the
// same result (the short way, angle <= pi); zero for the identity. Non-unit input is treated
// as its normalised direction.
std::array<double, 3> rotation_vector(double w, double x, double y, double z);

}  // namespace pf::plot
