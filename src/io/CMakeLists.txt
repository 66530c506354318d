kolsky_add_module(NAME io
  SOURCES results_file.cc summary.cc vtu.cc
  DEPENDS kolsky::hdf5)
