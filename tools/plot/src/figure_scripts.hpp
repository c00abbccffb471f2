#pragma once

#include <array>
#include <string>
#include <vector>

#include "plot_data.hpp"

namespace pf::plot {

struct FigureScript {
  std::string script_name;  // e.g. fig3_trajectory.gp
  std::string png_name;     // e.g. fig3_trajectory.png
  std::string text;
};

struct FigureSettings {
  std::string title;           // free text, escaped here
  std::string data_file_name;  // relative to the scripts' directory
  bool show_measured = false;  // draw measured position (faint) besides the true one
  std::array<std::array<double, 2>, kDataColumns.size()> column_range{};  // see PlotData
};

// The four gnuplot scripts reproducing the paper's Figures 3-6 from the derived data file.
std::vector<FigureScript> make_figure_scripts(const FigureSettings& settings);

}  // namespace pf::plot
