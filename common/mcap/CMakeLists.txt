# pf_mcap: self-written MCAP v0 writer/reader/salvage (the rosbag2 / Foxglove log format).
find_package(ZLIB REQUIRED)
find_path(PF_ZSTD_INCLUDE_DIR zstd.h REQUIRED)
find_library(PF_ZSTD_LIBRARY NAMES zstd REQUIRED)
find_path(PF_LZ4_INCLUDE_DIR lz4frame.h REQUIRED)
find_library(PF_LZ4_LIBRARY NAMES lz4 REQUIRED)

add_library(pf_mcap STATIC
  types.cpp
  byte_io.cpp
  records.cpp
  compression.cpp
  file_io.cpp
  data_walker.cpp
  writer.cpp
  reader.cpp
  salvage.cpp
  omgidl_evolution.cpp
)
# common/ is the include root, so headers are used as "mcap/writer.hpp".
target_include_directories(pf_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(pf_mcap PRIVATE ${PF_ZSTD_INCLUDE_DIR} ${PF_LZ4_INCLUDE_DIR})
target_link_libraries(pf_mcap PRIVATE ZLIB::ZLIB ${PF_ZSTD_LIBRARY} ${PF_LZ4_LIBRARY} pf_warnings)
set_target_properties(pf_mcap PROPERTIES POSITION_INDEPENDENT_CODE ON)
