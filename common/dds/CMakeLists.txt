# DDS layer (pf_dds) and the service skeleton (pf_app). Headers are included as "dds/<name>.hpp",
# so the include root is common/.
# DDS-Security files are checked with OpenSSL before Fast DDS reads them (security_check.hpp).
find_package(OpenSSL REQUIRED)
add_library(pf_dds STATIC
  locators.cpp
  log_rate_limit.cpp
  opaque_type.cpp
  spdp_capture.cpp
  network_setup.cpp
  discovery_restart.cpp
  participant.cpp
  security_check.cpp
  security_setup.cpp
  profiles.cpp
  screened_transport.cpp
  shm_startup_warning.cpp
  stop_signal.cpp
  thread_id_cache.cpp)
target_include_directories(pf_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The structural check of received RTPS datagrams: no Fast DDS in it, so pf-bench-core can time it.
add_library(pf_rtps_screen STATIC rtps_screen.cpp)
target_include_directories(pf_rtps_screen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pf_rtps_screen PRIVATE pf_warnings)
target_link_libraries(pf_dds
  PUBLIC pf_idl pf_rtps_screen fastrtps fastcdr ${CMAKE_DL_LIBS}
  PRIVATE spdlog::spdlog OpenSSL::Crypto pf_warnings)
# Profiles are read from the source tree (no install step); PF_DDS_PROFILES overrides at run time.
target_compile_definitions(pf_dds PRIVATE
  PF_DDS_PROFILES_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/profiles.xml")

add_library(pf_app STATIC
  guarded_main.cpp
  realtime_scheduling.cpp
  health.cpp
  logging.cpp
  options.cpp)
target_link_libraries(pf_app
  PUBLIC pf_dds CLI11::CLI11 spdlog::spdlog
  PRIVATE pf_warnings)

# Raw-CDR type support: publishes recorded bytes as they are (pf-bag play) and maps topic names to
# their generated types.
add_library(pf_dds_raw STATIC
  topic_types.cpp
  raw_cdr_type.cpp
  raw_publisher.cpp)
target_link_libraries(pf_dds_raw PUBLIC pf_dds PRIVATE pf_warnings)
