# The Python package flexlink (docs/python.md): the compiled module _flexlink and the pure-Python
# part in python/flexlink/, assembled in <build>/python/flexlink/ so that <build>/python is a
# complete package directory (scripts/setup.sh puts it on Debian's Python path with a .pth file).
pybind11_add_module(flexlink_python MODULE flexlink_py.cpp ${PROJECT_SOURCE_DIR}/app/SpeedRange.cpp)
set_target_properties(flexlink_python PROPERTIES OUTPUT_NAME _flexlink
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/flexlink)
target_link_libraries(flexlink_python PRIVATE flexlink)
target_compile_options(flexlink_python PRIVATE -Wall -Wextra)

file(GLOB FLEXLINK_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flexlink/*.py)
set(_copied)
foreach(src ${FLEXLINK_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/flexlink/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${CMAKE_CURRENT_BINARY_DIR}/flexlink/${name}
    DEPENDS ${src} VERBATIM)
  list(APPEND _copied ${CMAKE_CURRENT_BINARY_DIR}/flexlink/${name})
endforeach()
add_custom_target(flexlink_python_sources ALL DEPENDS ${_copied})
add_dependencies(flexlink_python flexlink_python_sources)

# pytest, one ctest per tests/python/test_*.py, against this build's module and CLI.
if(FLEXLINK_BUILD_TESTS)
  file(GLOB FLEXLINK_PY_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(test_file ${FLEXLINK_PY_TESTS})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} PYTHONDONTWRITEBYTECODE=1
                     FLEXLINK_CLI=$<TARGET_FILE:flexlink_cli> FLEXLINK_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                     ${FLEXLINK_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/python/run_pytest.py ${test_file}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 300)
  endforeach()
endif()
