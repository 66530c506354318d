kolsky_add_module(NAME fem
  SOURCES bar.cc pulse.cc dispersion.cc striker.cc bar_input.cc
  DEPENDS kolsky_core)
