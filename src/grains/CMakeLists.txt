kolsky_add_module(NAME grains
  SOURCES packing.cc tessellation.cc image_grains.cc specimen_file.cc specimen_recipe.cc disc_specimen.cc
  DEPENDS kolsky_dem kolsky_core Eigen3::Eigen kolsky::opencv kolsky::hdf5)
