#pragma once
// The pf-bag subcommands; each returns the process exit code and prints its own errors.
#include <filesystem>
#include <ostream>

namespace pf::bag {

// Summary of a recording; on a file without summary/footer it salvages and says where it
// stopped (exit 0, warning on stderr); on a corrupted file one line naming the offset (exit 1).
// Per-topic gaps and the recorder's QoS come from pf-logger's passiflight.gaps/.recorder
// metadata; without it (a file pf-logger did not close) they are reported as not recorded.
int run_info(const std::filesystem::path& file, bool json, std::ostream& out);
// One CSV per channel in DIR, exactly the logger's CSV format.
int run_export(const std::filesystem::path& file, const std::filesystem::path& csv_dir, std::ostream& out);
// Everything salvageable from IN into a complete, indexed OUT.
int run_recover(const std::filesystem::path& in, const std::filesystem::path& out_file, std::ostream& out);

}  // namespace pf::bag
