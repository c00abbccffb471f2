// pf-bag-play: the `play` subcommand on its own, until pf-bag hosts it.
#include <CLI/CLI.hpp>

#include "bag_play/play_command.hpp"

int main(int argc, char** argv) {
    CLI::App app{"pf-bag-play: replay MCAP recordings onto DDS"};
    app.require_subcommand(1);
    pf::bag::add_play_command(app);
    CLI11_PARSE(app, argc, argv);
    return 0;
}
