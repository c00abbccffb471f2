#include <exception>

#include <spdlog/spdlog.h>

#include "dds/app.hpp"

namespace pf::dds {

int guarded_main(const std::string& process_name, const std::function<int()>& body) {
    try {
        StopSignal::install();
        return body();
    } catch (const std::exception& e) {
        spdlog::error("{}: error: {}", process_name, e.what());
    } catch (...) {
        spdlog::error("{}: error: unknown exception", process_name);
    }
    spdlog::default_logger()->flush();
    return 1;
}

}  // namespace pf::dds
