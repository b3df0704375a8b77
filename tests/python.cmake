# The Python module's tests (tests/python/, pytest), when the module is built (python/): every
# documented call of docs/python.md against the lcrun program's files and answers.
if(TARGET lcrun_python)
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_module PROPERTIES LABELS "python" ENVIRONMENT
      "PYTHONPATH=$<TARGET_FILE_DIR:lcrun_python>;LCRUN_PATH=$<TARGET_FILE:lcrun>")
  add_custom_target(python_tests DEPENDS lcrun_python lcrun)
endif()
