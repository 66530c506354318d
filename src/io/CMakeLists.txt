kolsky_add_module(NAME io
<<<<<<< HEAD
  SOURCES flat_json.cc results_file.cc results_folder.cc summary.cc vtu.cc
=======
  SOURCES results_file.cc results_folder.cc summary.cc vtu.cc pvd.cc
>>>>>>> r20-snapshots
  DEPENDS kolsky::hdf5)
