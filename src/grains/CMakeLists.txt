kolsky_add_module(NAME grains
  SOURCES packing.cc tessellation.cc image_grains.cc specimen_file.cc specimen_recipe.cc disc_specimen.cc
  DEPENDS kolsky_dem kolsky_core Eigen3::Eigen ${OpenCV_LIBS} kolsky::hdf5)
target_include_directories(kolsky_grains SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
