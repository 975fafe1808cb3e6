# Installs the build tree into a scratch prefix, then configures, builds and
# runs tests/install (a consumer doing find_package(concord)) on the installed
# copy of one example and its gains file. Used by ctest.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
if(NOT CONFIG)
  set(CONFIG RelWithDebInfo)
endif()
if(NOT DATADIR)
  set(DATADIR share)
endif()
set(examples "${prefix}/${DATADIR}/concord/examples")
macro(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test step failed (${rc}): ${ARGN}")
  endif()
endmacro()
run(${CMAKE_COMMAND} --install "${CONCORD_BINARY_DIR}" --prefix "${prefix}" --config ${CONFIG})
# A sanitizer build's libraries need a consumer built with the same flags
# (SANITIZER_FLAGS; empty otherwise).
set(sanitizer_flags "${SANITIZER_FLAGS}")
run(${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${CONFIG}
    "-DCMAKE_CXX_FLAGS=${sanitizer_flags}" "-DCMAKE_EXE_LINKER_FLAGS=${sanitizer_flags}"
    -DCONCORD_EXAMPLE=${examples}/chapter6_zbf_qp.cc)
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build" --config ${CONFIG})
run("${WORK_DIR}/build/concord_consumer" "${examples}/data/chapter6_gains.json")
