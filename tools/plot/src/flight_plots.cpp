#include "plot/flight_plots.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

#include "figure_scripts.hpp"
#include "flight_table.hpp"
#include "gnuplot_process.hpp"
#include "plot_data.hpp"

namespace pf::plot {
namespace {

constexpr const char* kDataFileName = "flight_plot_data.dat";

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("cannot write '" + file.string() + "'");
}

std::filesystem::path log_file_for(const std::filesystem::path& script) {
  std::filesystem::path log = script;
  log += ".log";
  return log;
}

}  // namespace

bool gnuplot_available() { return find_gnuplot().has_value(); }

std::vector<std::filesystem::path> write_flight_plots(const std::filesystem::path& csv,
                                                      const std::filesystem::path& out_dir,
                                                      const PlotOptions& options) {
  // Validate the input completely before touching out_dir, so bad input leaves no debris.
  const std::vector<std::string> wanted(kCsvColumns.begin(), kCsvColumns.end());
  const PlotData data = derive_plot_data(read_flight_csv(csv, wanted));

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    throw std::runtime_error("cannot create plot directory '" + out_dir.string() +
                             "': " + ec.message());
  }
  write_plot_data(data, out_dir / kDataFileName, csv);

  FigureSettings settings;
  settings.title = options.title.empty() ? csv.filename().string() : options.title;
  settings.data_file_name = kDataFileName;
  settings.show_measured = data.measured_differs;
  settings.column_range = data.column_range;
  const std::vector<FigureScript> figures = make_figure_scripts(settings);
  for (const FigureScript& figure : figures) {
    write_text_file(out_dir / figure.script_name, figure.text);
  }

  // Scripts and data are written first on purpose: without gnuplot here, the user can still
  // render them elsewhere.
  const std::optional<std::filesystem::path> gnuplot = find_gnuplot();
  if (!gnuplot) {
    throw std::runtime_error("gnuplot not found on PATH (install gnuplot-nox); scripts left in '" +
                             out_dir.string() + "'");
  }

  std::vector<std::filesystem::path> pngs;
  for (const FigureScript& figure : figures) {
    const std::filesystem::path script = out_dir / figure.script_name;
    const std::filesystem::path png = out_dir / figure.png_name;
    const std::filesystem::path log = log_file_for(script);
    std::filesystem::remove(png, ec);  // a stale PNG must not pass for a fresh one
    run_gnuplot_script(*gnuplot, script, log);
    if (std::filesystem::file_size(png, ec) == 0 || ec) {
      throw std::runtime_error("gnuplot ran '" + script.string() + "' but wrote no '" +
                               png.string() + "'");
    }
    // Keep the log only when gnuplot had something to say (warnings).
    if (std::filesystem::file_size(log, ec) == 0 && !ec) std::filesystem::remove(log, ec);
    pngs.push_back(png);
  }
  return pngs;
}

}  // namespace pf::plot
