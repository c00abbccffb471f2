add_executable(pf_plot_tests
  synthetic_flight.cpp
  test_flight_plots.cpp
  test_flight_csv_errors.cpp
  test_gnuplot_errors.cpp
  test_rotation_vector.cpp
)
target_link_libraries(pf_plot_tests PRIVATE pf_plot pf_test_files GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_plot_tests PROPERTIES LABELS plot)
