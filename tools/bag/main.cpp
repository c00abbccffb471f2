// pf-bag: inspects, exports and repairs pf-logger's MCAP recordings.
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "bag_commands.hpp"
#ifdef PF_HAVE_BAG_PLAY
#include "bag_play/play_command.hpp"
#endif

int main(int argc, char** argv) {
    CLI::App app{"pf-bag: inspect, export and repair MCAP recordings of pf-logger"};
    app.require_subcommand(1);

    std::string info_file;
    bool info_json = false;
    auto* info = app.add_subcommand(
        "info", "duration, start/end, topics (type, count, rate, gaps), size, compression, the recorder's QoS; salvages a file "
                "without summary (exit 0 with a warning); a corrupted file is one error line naming the "
                "offset (exit 1)");
    info->add_option("FILE", info_file, "MCAP file")->required();
    info->add_flag("--json", info_json, "one JSON object instead of the table");

    std::string export_file, export_dir;
    auto* exp = app.add_subcommand("export", "one CSV per topic in exactly pf-logger's CSV format (for pf-flight-report)");
    exp->add_option("FILE", export_file, "MCAP file")->required();
    exp->add_option("--csv", export_dir, "output directory, created if missing")->required()->type_name("DIR");

    std::string recover_in, recover_out;
    auto* rec = app.add_subcommand("recover", "write everything readable of IN (e.g. a killed recording) into a complete OUT");
    rec->add_option("IN", recover_in, "damaged MCAP file")->required();
    rec->add_option("OUT", recover_out, "new MCAP file")->required();

#ifdef PF_HAVE_BAG_PLAY
    pf::bag::add_play_command(app);
#endif

    CLI11_PARSE(app, argc, argv);
    if (info->parsed()) return pf::bag::run_info(info_file, info_json, std::cout);
    if (exp->parsed()) return pf::bag::run_export(export_file, export_dir, std::cout);
    if (rec->parsed()) return pf::bag::run_recover(recover_in, recover_out, std::cout);
    return 0;  // a subcommand added by add_play_command ran from its own callback
}
