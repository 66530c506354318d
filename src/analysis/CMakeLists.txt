kolsky_add_module(NAME analysis
  SOURCES three_wave.cc fits.cc fragments.cc
  DEPENDS kolsky_core Eigen3::Eigen)
