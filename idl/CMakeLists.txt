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
