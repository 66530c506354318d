kolsky_add_module(NAME coupling
  SOURCES bar_coupling.cc particle_bar_coupling.cc
  DEPENDS kolsky_dem kolsky_fem)
