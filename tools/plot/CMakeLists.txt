# Flight-plot library: turns a flight CSV into PNG figures like the paper's Figures 3-6 by
# generating gnuplot scripts (kept beside the PNGs so users can tweak and re-run them).
add_library(pf_plot STATIC
  src/flight_plots.cpp
  src/flight_table.cpp
  src/plot_data.cpp
  src/figure_scripts.cpp
  src/gnuplot_process.cpp
  src/rotation_vector.cpp
)
# tools/ is the include root so users write #include "plot/flight_plots.hpp".
target_include_directories(pf_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(pf_plot PUBLIC cxx_std_20)
target_link_libraries(pf_plot PRIVATE pf_warnings)
