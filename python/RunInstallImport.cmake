# Installs the build tree into a scratch prefix and imports the installed
# package concord from there (not from the build tree): `import concord` and
# one call into the extension. Used by ctest (python.install_import).
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${CONCORD_BINARY_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(ENV{PYTHONPATH} "${prefix}/${SITE_DIR}")
if(PRELOAD)  # a sanitizer build: its runtimes first, no leak report from the interpreter
  set(ENV{LD_PRELOAD} "${PRELOAD}")
  set(ENV{ASAN_OPTIONS} "detect_leaks=0")
endif()
execute_process(
  COMMAND ${PYTHON} -c
    "import concord, os; p = os.path.realpath(concord.__file__); assert p.startswith(os.path.realpath('${prefix}')), p; K, S, E = concord.lqr([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0], [0.0, 1.0]], [[1.0]]); assert abs(K[0, 0] - 1.0) < 1e-9, K; print('installed concord', concord.__version__, 'at', p)"
  WORKING_DIRECTORY "${WORK_DIR}"  # not the build tree's python/, which holds a concord/ too
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "importing the installed concord failed (${rc})")
endif()
