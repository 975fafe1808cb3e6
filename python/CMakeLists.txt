# The Python module `concord` (docs/python.md): the extension concord._concord
# (pybind11) and the pure-Python package around it. The package is laid out in
# the build tree at build/python/concord/, so `PYTHONPATH=build/python python3
# -c "import concord"` works without installing; `cmake --install` puts it in
# CONCORD_PYTHON_INSTALL_DIR under the prefix.

execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE concord_numpy_rc
                OUTPUT_QUIET ERROR_QUIET)
if(NOT concord_numpy_rc EQUAL 0)
  message(STATUS "concord: numpy not found for ${Python3_EXECUTABLE}; the Python module is not built")
  return()
endif()
message(STATUS "concord: building the Python module for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

set(CONCORD_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE PATH "Where `cmake --install` puts the package concord (relative: under the prefix)")
set(concord_python_build_dir "${CMAKE_CURRENT_BINARY_DIR}/concord")

file(GLOB concord_python_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc")
# NO_EXTRAS: no LTO and no stripping (the libraries it links are built without LTO).
pybind11_add_module(concord_python MODULE NO_EXTRAS ${concord_python_srcs})
target_include_directories(concord_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(concord_python PRIVATE concord::problems concord::design concord::online concord::gains
                      concord::io nlohmann_json::nlohmann_json concord_warnings)
set_target_properties(concord_python PROPERTIES
  OUTPUT_NAME _concord
  LIBRARY_OUTPUT_DIRECTORY "${concord_python_build_dir}"
  # Installed in <prefix>/<libdir>/pythonX.Y/site-packages/concord/: three levels up is <prefix>/<libdir>.
  INSTALL_RPATH "$ORIGIN/../../..")
target_compile_definitions(concord_python PRIVATE CONCORD_VERSION="${PROJECT_VERSION}")

# The pure-Python files, copied beside the extension on every build.
file(GLOB concord_python_py CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/concord/*.py")
set(concord_python_py_out)
foreach(f IN LISTS concord_python_py)
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT "${concord_python_build_dir}/${name}"
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} "${concord_python_build_dir}/${name}"
                     DEPENDS ${f} COMMENT "python/concord/${name}")
  list(APPEND concord_python_py_out "${concord_python_build_dir}/${name}")
endforeach()
add_custom_target(concord_python_files ALL DEPENDS ${concord_python_py_out})
add_dependencies(concord_python concord_python_files concord)

install(TARGETS concord_python LIBRARY DESTINATION "${CONCORD_PYTHON_INSTALL_DIR}/concord")
install(FILES ${concord_python_py} DESTINATION "${CONCORD_PYTHON_INSTALL_DIR}/concord")

if(CONCORD_BUILD_TESTS)
  # pytest (python3-pytest from Debian) on python/tests and the examples of
  # examples/python, against the module in the build tree; label `python`.
  set(concord_python_env
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
      "CONCORD_TOOL=$<TARGET_FILE:concord>"
      "CONCORD_DATA_DIR=${CONCORD_DATA_DIR}"
      "CONCORD_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "PYTHONDONTWRITEBYTECODE=1")
  if(CONCORD_SANITIZE)
    # An instrumented extension in the plain interpreter: the sanitizer runtimes
    # first, and no leak report at exit (the interpreter keeps what it allocated).
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(concord_python_preload "${asan}:${ubsan}")
    list(APPEND concord_python_env "LD_PRELOAD=${concord_python_preload}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  file(GLOB concord_python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
  foreach(t IN LISTS concord_python_tests)
    get_filename_component(stem ${t} NAME_WE)
    add_test(NAME python.${stem}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${stem} PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT "${concord_python_env}")
  endforeach()
  file(GLOB concord_python_examples CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/examples/python/*.py")
  foreach(e IN LISTS concord_python_examples)
    get_filename_component(stem ${e} NAME_WE)
    add_test(NAME python.examples.${stem} COMMAND ${Python3_EXECUTABLE} ${e} --short
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.examples.${stem} PROPERTIES LABELS python TIMEOUT 600
                         ENVIRONMENT "${concord_python_env}")
  endforeach()
  # The installed package imports: install into a scratch prefix, import from there.
  add_test(NAME python.install_import
           COMMAND ${CMAKE_COMMAND} -DCONCORD_BINARY_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
                   -DPYTHON=${Python3_EXECUTABLE} -DSITE_DIR=${CONCORD_PYTHON_INSTALL_DIR}
                   "-DPRELOAD=${concord_python_preload}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/RunInstallImport.cmake)
  set_tests_properties(python.install_import PROPERTIES LABELS python TIMEOUT 600)
endif()
