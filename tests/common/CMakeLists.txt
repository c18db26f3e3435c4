# common/: LCM port reservation, the process runner, config files, the error translation.
zimp_add_test(common_test SOURCES lcm_url_test.cpp process_test.cpp LIBS zimp_common LABELS common)
