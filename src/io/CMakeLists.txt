kolsky_add_module(NAME io
  SOURCES flat_json.cc results_file.cc results_folder.cc summary.cc vtu.cc pvd.cc
  DEPENDS kolsky::hdf5)
