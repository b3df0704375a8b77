# report.html in a real browser (tests/browser/report_browser_test.py): headless Chromium through
# Selenium, from file://, on the Puma at a small n_d, a planar arm, a time-extended spec and a
# spec without a robot.
# scripts/setup.sh installs chromium, chromium-driver and python3-selenium with the test tools;
# the system Python is the one python3-selenium is installed for.
find_program(LC_CHROMEDRIVER chromedriver PATHS /usr/bin)
find_program(LC_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LC_CHROMEDRIVER AND LC_SYSTEM_PYTHON)
  add_test(NAME report_browser
           COMMAND ${LC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_browser_test.py
                   $<TARGET_FILE:lcrun> ${CMAKE_CURRENT_BINARY_DIR}/report_browser
                   specs/puma560.lc,n_d=8 specs/planar3r_faults.lc specs/planar2r_time_window.lc
                   ${CMAKE_CURRENT_SOURCE_DIR}/browser/abstract2.lc
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(report_browser PROPERTIES LABELS browser TIMEOUT 300)
else()
  message(WARNING "report_browser not registered: chromedriver or /usr/bin/python3 not found "
                  "(scripts/setup.sh release installs chromium-driver and python3-selenium)")
endif()
