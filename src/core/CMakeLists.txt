kolsky_add_module(NAME core
  SOURCES parameters.cc
  DEPENDS kolsky_io)
