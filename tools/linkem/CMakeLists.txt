# pf-linkem: delay, jitter and loss on a lab link where the kernel has no netem (tools/labnet).
add_library(pf_linkem STATIC link_model.cpp)
target_include_directories(pf_linkem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pf_linkem PRIVATE pf_warnings)
add_executable(pf-linkem main.cpp)
target_link_libraries(pf-linkem PRIVATE pf_linkem CLI11::CLI11 nlohmann_json::nlohmann_json pf_warnings)
