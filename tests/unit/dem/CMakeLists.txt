kolsky_unit_test(NAME test_dem_kernels SOURCES kernels_test.cc DEPENDS kolsky_dem)
kolsky_unit_test(NAME test_dem_model SOURCES model_test.cc DEPENDS kolsky_dem)
add_executable(kolsky_dem_bench bench_main.cc)
target_link_libraries(kolsky_dem_bench kolsky_dem)
kolsky_setup_target(kolsky_dem_bench)
kolsky_unit_test(NAME test_dem_kernel_lanes SOURCES kernel_lanes_test.cc DEPENDS kolsky_dem)
kolsky_unit_test(NAME test_dem_parts
  SOURCES neighbour_list_test.cc walls_test.cc energy_account_test.cc crack_log_test.cc stable_step_test.cc
  DEPENDS kolsky_dem)
kolsky_unit_test(NAME test_dem_particle_bar SOURCES particle_bar_test.cc DEPENDS kolsky_dem)
