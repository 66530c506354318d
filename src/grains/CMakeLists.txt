kolsky_add_module(NAME grains
  SOURCES packing.cc tessellation.cc image_grains.cc specimen_file.cc
  DEPENDS kolsky_core Eigen3::Eigen kolsky::opencv kolsky::hdf5)
