# pf-discovery: the lab network's Fast DDS discovery server (issue 12).
add_executable(pf-discovery main.cpp)
target_link_libraries(pf-discovery PRIVATE pf_app spdlog::spdlog pf_warnings)
