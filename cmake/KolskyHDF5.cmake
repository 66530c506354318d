# Picks the HDF5 C library that deal.II itself links, or the serial one when
# deal.II was built without HDF5. Defines the target kolsky::hdf5 when found;
# without it the modules that need it are left out.
set(_kolsky_hdf5_flavour serial)
foreach(lib IN LISTS DEAL_II_LIBRARIES DEAL_II_LIBRARIES_RELEASE)
  if(lib MATCHES "hdf5_openmpi|hdf5/openmpi/")
    set(_kolsky_hdf5_flavour openmpi)
  elseif(lib MATCHES "hdf5_mpich|hdf5/mpich/")
    set(_kolsky_hdf5_flavour mpich)
  endif()
endforeach()
find_path(KOLSKY_HDF5_${_kolsky_hdf5_flavour}_INCLUDE_DIR hdf5.h
  HINTS /usr/include/hdf5/${_kolsky_hdf5_flavour} NO_DEFAULT_PATH)
find_library(KOLSKY_HDF5_${_kolsky_hdf5_flavour}_LIBRARY NAMES hdf5_${_kolsky_hdf5_flavour} hdf5
  HINTS /usr/lib/x86_64-linux-gnu/hdf5/${_kolsky_hdf5_flavour} /usr/lib/x86_64-linux-gnu)
if(NOT KOLSKY_HDF5_${_kolsky_hdf5_flavour}_INCLUDE_DIR OR NOT KOLSKY_HDF5_${_kolsky_hdf5_flavour}_LIBRARY)
  message(STATUS "HDF5 (${_kolsky_hdf5_flavour}) not found: the modules that write results need libhdf5-dev")
  return()
endif()
message(STATUS "HDF5 flavour ${_kolsky_hdf5_flavour}: ${KOLSKY_HDF5_${_kolsky_hdf5_flavour}_LIBRARY}")
add_library(kolsky::hdf5 INTERFACE IMPORTED)
set_target_properties(kolsky::hdf5 PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES ${KOLSKY_HDF5_${_kolsky_hdf5_flavour}_INCLUDE_DIR}
  INTERFACE_LINK_LIBRARIES ${KOLSKY_HDF5_${_kolsky_hdf5_flavour}_LIBRARY})
