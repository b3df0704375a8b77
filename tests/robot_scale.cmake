# Robot files at scale (tests/src/e2e/robot_file_e2e_test.cc): a 100,000-link URDF chain must load
# within the TIMEOUT (a hang, or a quadratic step, fails it). The gtest case is DISABLED_ so
# that gtest_discover_tests does not run it a second time without the bound.
if(TARGET src_e2e_tests)
  add_test(NAME UrdfE2e.HundredThousandLinkChainLoadsInTime
           COMMAND src_e2e_tests --gtest_also_run_disabled_tests
                   --gtest_filter=UrdfE2e.DISABLED_HundredThousandLinkChainLoads
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(UrdfE2e.HundredThousandLinkChainLoadsInTime PROPERTIES LABELS e2e TIMEOUT 120)
endif()
