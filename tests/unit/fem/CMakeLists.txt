kolsky_unit_test(NAME test_fem_bar
  SOURCES bar_test.cc
  DEPENDS kolsky_fem)
kolsky_unit_test(NAME test_fem_dispersion
  SOURCES dispersion_test.cc
  DEPENDS kolsky_fem Eigen3::Eigen)
kolsky_unit_test(NAME test_fem_pulse
  SOURCES pulse_test.cc
  DEPENDS kolsky_fem)
kolsky_unit_test(NAME test_fem_stiffness_operator
  SOURCES stiffness_operator_test.cc
  DEPENDS kolsky_fem)
kolsky_unit_test(NAME test_fem_face_trace
  SOURCES face_trace_test.cc
  DEPENDS kolsky_fem)
kolsky_unit_test(NAME test_fem_thread_count
  SOURCES thread_count_test.cc
  DEPENDS kolsky_fem)
