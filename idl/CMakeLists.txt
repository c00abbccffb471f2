# Types are generated at build time from the topic contract; generated code is never committed.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(PF_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/passiflight.idl)
set(PF_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(PF_IDL_GENERATED
  ${PF_IDL_GEN_DIR}/passiflight.h
  ${PF_IDL_GEN_DIR}/passiflight.cxx
  ${PF_IDL_GEN_DIR}/passiflightPubSubTypes.h
  ${PF_IDL_GEN_DIR}/passiflightPubSubTypes.cxx)

# fastddsgen refuses to write into a directory that does not exist yet.
add_custom_command(
  OUTPUT ${PF_IDL_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PF_IDL_GEN_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -d ${PF_IDL_GEN_DIR} ${PF_IDL_FILE}
  DEPENDS ${PF_IDL_FILE}
  COMMENT "fastddsgen passiflight.idl"
  VERBATIM)

# No pf_warnings here: the generated code is not ours to keep warning-clean.
add_library(pf_idl STATIC ${PF_IDL_GENERATED})
target_include_directories(pf_idl PUBLIC ${PF_IDL_GEN_DIR})
target_link_libraries(pf_idl PUBLIC fastrtps fastcdr)
set_target_properties(pf_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The MCAP recorder embeds the IDL text as its schema, so C++ needs the contract's path.
add_library(pf_idl_source INTERFACE)
target_compile_definitions(pf_idl_source INTERFACE PF_IDL_FILE="${PF_IDL_FILE}")
target_link_libraries(pf_idl PUBLIC pf_idl_source)

# px4_msgs of the PX4 firmware line pf-px4-bridge speaks (idl/px4/<line>/), with ROS 2 type names.
# Another line: a directory beside v1_15 and its row in common/px4/release.cpp.
set(PF_PX4_RELEASE_DIR v1_15 CACHE STRING "idl/px4/<dir> whose px4_msgs layouts pf-px4-bridge is built with")
set(PF_PX4_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/px4/${PF_PX4_RELEASE_DIR}/px4_msgs.idl)
set(PF_PX4_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen_px4)
set(PF_PX4_GENERATED
  ${PF_PX4_GEN_DIR}/px4_msgs.h
  ${PF_PX4_GEN_DIR}/px4_msgs.cxx
  ${PF_PX4_GEN_DIR}/px4_msgsPubSubTypes.h
  ${PF_PX4_GEN_DIR}/px4_msgsPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${PF_PX4_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PF_PX4_GEN_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -d ${PF_PX4_GEN_DIR} ${PF_PX4_IDL_FILE}
  DEPENDS ${PF_PX4_IDL_FILE}
  COMMENT "fastddsgen px4/${PF_PX4_RELEASE_DIR}/px4_msgs.idl"
  VERBATIM)
add_library(pf_px4_msgs STATIC ${PF_PX4_GENERATED})
target_include_directories(pf_px4_msgs PUBLIC ${PF_PX4_GEN_DIR})
target_link_libraries(pf_px4_msgs PUBLIC fastrtps fastcdr)
target_compile_definitions(pf_px4_msgs PUBLIC PF_PX4_BUILT_RELEASE="${PF_PX4_RELEASE_DIR}")
