kolsky_add_module(NAME core
  SOURCES parameters.cc csv_table.cc
  DEPENDS kolsky_io)
