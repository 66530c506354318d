kolsky_add_module(NAME core
  SOURCES parameters.cc csv_table.cc binary_record.cc checkpoint_file.cc
  DEPENDS kolsky_io)
