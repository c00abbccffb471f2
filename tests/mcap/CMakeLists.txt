# Tests for pf_mcap (label "mcap"), plus an interop check against the reference TypeScript
# reader @mcap/core (label "mcap-node") when node and npm are available.
add_executable(pf_mcap_tests
  mcap_test_support.cpp
  roundtrip_test.cpp
  corruption_test.cpp
  salvage_test.cpp
  omgidl_evolution_test.cpp
)
target_link_libraries(pf_mcap_tests PRIVATE pf_mcap pf_idl_source GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_mcap_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mcap)

# Writes the files the Node reader checks (a test helper, not a product tool).
add_executable(pf-mcap-interop-writer interop_writer.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(pf-mcap-interop-writer PRIVATE pf_mcap ZLIB::ZLIB pf_warnings)

find_program(PF_NODE_EXECUTABLE node)
find_program(PF_NPM_EXECUTABLE npm)
if(PF_NODE_EXECUTABLE AND PF_NPM_EXECUTABLE)
  add_test(NAME mcap_node_interop
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/node_interop.sh
                   ${CMAKE_BINARY_DIR}/node_test_deps
                   $<TARGET_FILE:pf-mcap-interop-writer>
                   ${CMAKE_CURRENT_SOURCE_DIR}/read_with_mcap_core.cjs
                   ${CMAKE_CURRENT_BINARY_DIR}/node_interop)
  set_tests_properties(mcap_node_interop PROPERTIES LABELS mcap-node TIMEOUT 600)
endif()
