kolsky_unit_test(NAME test_analysis SOURCES three_wave_test.cc fits_test.cc crack_pattern_test.cc disc_elasticity_test.cc DEPENDS kolsky_analysis)
