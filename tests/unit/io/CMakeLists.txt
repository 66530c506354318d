kolsky_unit_test(NAME test_io_results SOURCES results_test.cc results_folder_test.cc summary_test.cc pvd_test.cc DEPENDS kolsky_io)
