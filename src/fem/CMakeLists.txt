kolsky_add_module(NAME fem
  SOURCES bar.cc bar_assembly.cc bar_stepping.cc face_trace.cc largest_eigenvalue.cc sums.cc cell_stiffness.cc benchmark.cc pulse.cc dispersion.cc striker.cc bar_input.cc
  DEPENDS kolsky_core)
