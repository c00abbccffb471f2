add_library(pf_math STATIC quaternion.cpp)
target_include_directories(pf_math PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_math PUBLIC Eigen3::Eigen PRIVATE pf_warnings)
