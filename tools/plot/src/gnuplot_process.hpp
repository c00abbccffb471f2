#pragma once

#include <filesystem>
#include <optional>

namespace pf::plot {

// The first executable "gnuplot" on PATH.
std::optional<std::filesystem::path> find_gnuplot();

// Runs `gnuplot <script file name>` with the script's directory as working directory, so the
// script's relative file names work the same when a user re-runs it by hand. stdout and stderr
// go to log_file. Throws std::runtime_error with gnuplot's first error line on failure.
void run_gnuplot_script(const std::filesystem::path& gnuplot,
                        const std::filesystem::path& script,
                        const std::filesystem::path& log_file);

}  // namespace pf::plot
