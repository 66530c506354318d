kolsky_add_module(NAME grains
  SOURCES packing.cc tessellation.cc image_grains.cc specimen_file.cc
  DEPENDS kolsky_core Eigen3::Eigen ${OpenCV_LIBS} kolsky::hdf5)
target_include_directories(kolsky_grains SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
