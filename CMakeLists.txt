# Concord — the one build. Layout and data flow: README.md ("Layout").
cmake_minimum_required(VERSION 3.22)
project(concord VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

option(CONCORD_BUILD_TESTS "Build the GoogleTest suites and tests/install" ON)
option(CONCORD_BUILD_BENCH "Build the benchmarks in bench/" OFF)
option(CONCORD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUILD_SHARED_LIBS "Build the concord libraries as shared libraries" ON)
option(CONCORD_WERROR "Treat compiler warnings as errors (on in CI)" ON)
option(CONCORD_BUILD_PYTHON "Build the Python module concord (python/) when pybind11 and numpy are found" ON)
option(CONCORD_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (clang, in its own build folder; fuzz/README.md)" OFF)
set(CONCORD_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
    CACHE PATH "Public accuracy suites (SDPLIB, CAREX/DAREX, Maros-Meszaros); see tests/data/README.md")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# ---- dependencies --------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)  # MAT files: `design -o X.mat`, `simulate --format mat`
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(ConcordSuiteSparse REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Odeint
find_package(Threads REQUIRED)

# yaml-cpp 0.7 exports the un-namespaced target `yaml-cpp`.
if(NOT TARGET concord_yaml_cpp)
  add_library(concord_yaml_cpp INTERFACE)
  target_link_libraries(concord_yaml_cpp INTERFACE yaml-cpp)
  add_library(concord::yaml_cpp ALIAS concord_yaml_cpp)
endif()

# ---- warnings and sanitizers ---------------------------------------------
add_library(concord_warnings INTERFACE)
target_compile_options(concord_warnings INTERFACE -Wall -Wextra $<$<BOOL:${CONCORD_WERROR}>:-Werror>)
set(CONCORD_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
if(CONCORD_SANITIZE)
  add_compile_options(${CONCORD_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 with -fsanitize=address at -O2 warns that std::regex's internal
  # std::function "may be used uninitialized" (a false positive of the
  # instrumented code; tests/repository/chapter_files_test.cc stopped the
  # RelWithDebInfo sanitizer build on it). The Release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
# The fuzz build: everything instrumented for libFuzzer's coverage, under ASan + UBSan.
if(CONCORD_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CONCORD_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14 (fuzz/README.md)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- modules -------------------------------------------------------------
# One target per module; sources are every .cc under <module>/src, public
# headers under <module>/include/concord/<module>/.
function(concord_module name)
  cmake_parse_arguments(M "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${name}/src/*.cc")
  if(NOT srcs)  # a module whose sources have not landed yet still gets a target
    set(srcs "${CMAKE_CURRENT_BINARY_DIR}/concord_${name}_empty.cc")
    file(WRITE "${srcs}" "// module ${name}: no sources yet\n")
  endif()
  add_library(concord_${name} ${srcs})
  add_library(concord::${name} ALIAS concord_${name})
  set_target_properties(concord_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(concord_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${name}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src)
  target_link_libraries(concord_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS} $<BUILD_INTERFACE:concord_warnings>)
endfunction()

# Reading and writing files safely, shared by every reader and writer: the
# input limits, the one input error (with its field), bounded reading, and
# atomic writing (temporary file, then rename). The standard library only.
concord_module(io)
# MAT files (MAT v5, compressed) for MATLAB, Octave and scipy: the one
# wrapper of matio, written atomically like every output (io/atomic_file.h).
concord_module(mat PUBLIC_DEPS Eigen3::Eigen PRIVATE_DEPS concord::io PkgConfig::MATIO)
concord_module(models PUBLIC_DEPS Eigen3::Eigen PRIVATE_DEPS Boost::headers)
# The gains contract (typed gains, certificates re-checked with Eigen, the
# one gains-file reader): shared by design (which writes) and online (which
# reads), with no optimisation library and no YAML.
concord_module(gains PUBLIC_DEPS Eigen3::Eigen PRIVATE_DEPS concord::io nlohmann_json::nlohmann_json)
concord_module(design PUBLIC_DEPS concord::models concord::gains concord::io Eigen3::Eigen
               PRIVATE_DEPS concord::mat PkgConfig::IPOPT NLopt::nlopt Ceres::ceres)
target_compile_definitions(concord_design PRIVATE CONCORD_VERSION="${PROJECT_VERSION}")
concord_module(online PUBLIC_DEPS concord::models concord::gains Eigen3::Eigen
               PRIVATE_DEPS SuiteSparse::CHOLMOD SuiteSparse::LDL SuiteSparse::AMD Threads::Threads)
# Calls between the online library's own functions (the per-step hot path)
# need not go through the PLT: nothing interposes them.
target_compile_options(concord_online PRIVATE -fno-semantic-interposition)
concord_module(problems PUBLIC_DEPS concord::io concord::models concord::design concord::online nlohmann_json::nlohmann_json
               PRIVATE_DEPS concord::mat concord_yaml_cpp Boost::headers)
target_compile_definitions(concord_problems PRIVATE CONCORD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# ---- the command-line tool -----------------------------------------------
file(GLOB concord_tool_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tools/concord/*.cc")
add_executable(concord ${concord_tool_srcs})
target_link_libraries(concord PRIVATE concord::problems concord::design concord::online CLI11::CLI11
                      nlohmann_json::nlohmann_json concord_yaml_cpp concord_warnings)

# ---- sweeps on MPI (built when MPI is found; the plain `concord` never links it)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  concord_module(distributed PUBLIC_DEPS concord::problems nlohmann_json::nlohmann_json PRIVATE_DEPS MPI::MPI_CXX)
  add_executable(concord-mpi ${CMAKE_CURRENT_SOURCE_DIR}/tools/concord-mpi/main.cc)
  target_link_libraries(concord-mpi PRIVATE concord::distributed concord::problems MPI::MPI_CXX CLI11::CLI11
                        nlohmann_json::nlohmann_json concord_warnings)
  message(STATUS "concord: MPI found (${MPIEXEC_EXECUTABLE}); building concord::distributed and concord-mpi")
else()
  message(STATUS "concord: MPI not found; concord-mpi is not built")
endif()

# ---- examples ------------------------------------------------------------
# Programs as an embedding user writes them (README.md, "Embedding a
# controller"): each links the online library (which brings the gains reader)
# and the models of its plant, nothing else, runs its own loop and checks its
# outcome in its exit status. ctest runs each from the source tree, where it
# finds its committed gains file (examples/data/).
file(GLOB concord_example_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cc")
foreach(src IN LISTS concord_example_srcs)
  get_filename_component(stem ${src} NAME_WE)
  add_executable(example_${stem} ${src})
  target_link_libraries(example_${stem} PRIVATE concord::online concord::models concord_warnings)
endforeach()

# ---- tests ---------------------------------------------------------------
if(CONCORD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One executable per test file: tests/<module>/<name>_test.cc -> concord_test_<module>_<name>.
  file(GLOB_RECURSE concord_test_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cc")
  file(GLOB_RECURSE concord_test_support CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/support/*.cc")
  add_library(concord_test_support STATIC ${concord_test_support} ${CMAKE_CURRENT_SOURCE_DIR}/tests/support/checkers.h)
  set_target_properties(concord_test_support PROPERTIES LINKER_LANGUAGE CXX)
  # Tests may reach private helpers as "design/src/internal/<name>.h".
  target_include_directories(concord_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  # The MMQP reader (support/mmqp_reader.cc) fills online::SparseQpProblem, a
  # plain struct: its headers only, no link to the module.
  target_include_directories(concord_test_support PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/online/include
                             ${CMAKE_CURRENT_SOURCE_DIR}/models/include)
  target_link_libraries(concord_test_support PUBLIC Eigen3::Eigen GTest::gtest nlohmann_json::nlohmann_json concord_warnings)
  target_compile_definitions(concord_test_support PUBLIC
    CONCORD_DATA_DIR="${CONCORD_DATA_DIR}"
    CONCORD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    CONCORD_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    CONCORD_TOOL="$<TARGET_FILE:concord>"
    CONCORD_BUILD_TYPE="$<CONFIG>")
  # A test may size its work for the sanitizer build (e.g. Chapter 5's horizons).
  if(CONCORD_SANITIZE)
    target_compile_definitions(concord_test_support PUBLIC CONCORD_SANITIZE_BUILD=1)
    # More of GCC 12's flow-based warnings misfire on the instrumented test
    # code, which inlines far more of the standard library than ours: a
    # std::istringstream move-assignment "writes 1 byte into a region of size
    # 0" (tests/online/sparse_qp_test.cc). The libraries compile clean with only
    # -Wno-maybe-uninitialized (above); the Release build keeps them all errors.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(concord_test_support PUBLIC -Wno-stringop-overflow -Wno-stringop-overread -Wno-array-bounds)
    endif()
  endif()
  foreach(src IN LISTS concord_test_srcs)
    file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}/tests" "${src}")
    get_filename_component(dir "${rel}" DIRECTORY)
    if(dir MATCHES "^install")
      continue()
    endif()
    if(dir MATCHES "^distributed" AND NOT TARGET concord_distributed)
      continue()  # no MPI on this machine
    endif()
    get_filename_component(stem "${rel}" NAME_WE)
    string(REGEX REPLACE "_test$" "" stem "${stem}")
    string(REPLACE "/" "_" dir "${dir}")
    set(tgt concord_test_${dir}_${stem})
    add_executable(${tgt} ${src})
    # A suite links the module it tests (tests/<module>/...), so one module's
    # work in progress never stops another module's tests from building.
    string(REGEX REPLACE "_.*$" "" module "${dir}")
    if(module STREQUAL "tools")
      set(module problems)
    endif()
    target_link_libraries(${tgt} PRIVATE concord_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
    if(TARGET concord::${module})  # tests/repository checks files, no module
      target_link_libraries(${tgt} PRIVATE concord::${module})
    endif()
    file(READ "${src}" test_text)
    if(module STREQUAL "problems" OR dir MATCHES "^tools" OR test_text MATCHES "RunConcord")
      add_dependencies(${tgt} concord)  # these suites run the command-line tool
    endif()
    if(dir MATCHES "^distributed")
      # mpirun with several ranks on two cores: alone, not beside other suites.
      add_dependencies(${tgt} concord concord-mpi)
      target_compile_definitions(${tgt} PRIVATE CONCORD_MPI_TOOL="$<TARGET_FILE:concord-mpi>"
                                 CONCORD_MPIEXEC="${MPIEXEC_EXECUTABLE}")
      # Under the sanitizers, Open MPI's own allocations kept until exit are
      # suppressed by name (tests/distributed/lsan_open_mpi.supp); ours are not.
      set(mpi_test_env "")
      if(CONCORD_SANITIZE)
        set(mpi_test_env
            "LSAN_OPTIONS=fast_unwind_on_malloc=0:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tests/distributed/lsan_open_mpi.supp")
      endif()
      gtest_discover_tests(${tgt} TEST_PREFIX "${dir}." DISCOVERY_TIMEOUT 60
                           PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT "${mpi_test_env}")
    else()
      # A GTEST_SKIP shows as "Skipped" in ctest's summary, not as a pass.
      gtest_discover_tests(${tgt} TEST_PREFIX "${dir}." DISCOVERY_TIMEOUT 60
                           PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
    endif()
  endforeach()

  foreach(src IN LISTS concord_example_srcs)
    get_filename_component(stem ${src} NAME_WE)
    add_test(NAME examples.${stem} COMMAND example_${stem} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(examples.${stem} PROPERTIES TIMEOUT 600)  # as the suites: sanitizer builds are slow
  endforeach()

  # tests/install: install into a scratch prefix, then build and run a consumer project
  # (with the sanitizer flags of a sanitizer build, whose libraries need them).
  set(install_test_sanitizer_flags "")
  if(CONCORD_SANITIZE)
    string(JOIN " " install_test_sanitizer_flags ${CONCORD_SANITIZER_FLAGS})
  endif()
  add_test(NAME install.consumer_project
           COMMAND ${CMAKE_COMMAND}
             -DCONCORD_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}
             -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/tests/install
             -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
             -DCONFIG=$<CONFIG>
             -DDATADIR=${CMAKE_INSTALL_DATADIR}
             "-DSANITIZER_FLAGS=${install_test_sanitizer_flags}"
             -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/RunInstallTest.cmake)
  set_tests_properties(install.consumer_project PROPERTIES TIMEOUT 900)

  # tests/browser: a short `concord reproduce`, every page opened in headless
  # Chromium (Debian's chromium, chromium-driver, python3-selenium; scripts/setup
  # installs them) from file://; screenshots kept in the build tree.
  # `ctest -L browser` runs it alone, `ctest -LE browser` everything else.
  find_program(CONCORD_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT CONCORD_SYSTEM_PYTHON3)
    set(CONCORD_SYSTEM_PYTHON3 python3)
  endif()
  add_test(NAME browser.report_pages
           COMMAND ${CONCORD_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser/report_pages.py
                   --concord $<TARGET_FILE:concord> --out ${CMAKE_CURRENT_BINARY_DIR}/browser_report)
  set_tests_properties(browser.report_pages PROPERTIES LABELS browser TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# ---- the Python module (after the tests: its pytest suites are ctest tests) ----
# pybind11 from Debian (pybind11-dev) against the Debian interpreter
# (/usr/bin/python3, whose numpy the module and its tests use); off with a
# message when either is missing.
if(CONCORD_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "concord: pybind11 or Python 3 development files not found; the Python module is not built")
  endif()
endif()

# ---- fuzzing ---------------------------------------------------------------
# One libFuzzer target per reader (fuzz/README.md), each with its seed
# corpus: the shipped files it reads, plus fuzz/corpus/<target> and the
# crashers found, fuzz/regressions/<target>. The default build replays all of
# them through the same target code on every test run (fuzz.replay_<target>).
set(concord_fuzz_targets problem sdpa riccati gains identify_csv dense_qp2d)
set(concord_fuzz_seeds_problem problems/data)
set(concord_fuzz_seeds_sdpa tests/data/sdplib tests/design/data)
set(concord_fuzz_seeds_riccati tests/data/riccati)
set(concord_fuzz_seeds_gains tests/gains/data examples/data)
set(concord_fuzz_seeds_identify_csv)
set(concord_fuzz_seeds_dense_qp2d)
function(concord_fuzz_executable target name)
  set(srcs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_${name}.cc ${ARGN})
  if(name STREQUAL "dense_qp2d")
    list(APPEND srcs ${CMAKE_CURRENT_SOURCE_DIR}/tests/support/qp2d_enumeration.cc)
  endif()
  add_executable(${target} ${srcs})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE concord::problems concord::design concord::online concord::gains
                        concord_warnings)
endfunction()
if(CONCORD_BUILD_FUZZ)
  foreach(name IN LISTS concord_fuzz_targets)
    concord_fuzz_executable(fuzz_${name} ${name})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
elseif(CONCORD_BUILD_TESTS)
  foreach(name IN LISTS concord_fuzz_targets)
    concord_fuzz_executable(fuzz_replay_${name} ${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/replay_main.cc)
    set(dirs)
    foreach(d IN LISTS concord_fuzz_seeds_${name} ITEMS fuzz/corpus/${name} fuzz/regressions/${name})
      list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/${d})
    endforeach()
    add_test(NAME fuzz.replay_${name} COMMAND fuzz_replay_${name} ${dirs})
    set_tests_properties(fuzz.replay_${name} PROPERTIES TIMEOUT 600)
  endforeach()
endif()

# ---- benchmarks ----------------------------------------------------------
if(CONCORD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB concord_bench_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc")
  # bench/sdp_ch2_vs_sdpa.cc times SDPA's library (Debian libsdpa-dev, a
  # benchmark-only dependency, README.md "Building by hand"): built only when
  # it is there.
  find_library(CONCORD_SDPA_LIBRARY NAMES libsdpa.a sdpa)
  find_path(CONCORD_SDPA_INCLUDE_DIR sdpa_call.h)
  foreach(src IN LISTS concord_bench_srcs)
    get_filename_component(stem ${src} NAME_WE)
    if(stem STREQUAL "sdp_ch2_vs_sdpa")
      if(NOT CONCORD_SDPA_LIBRARY OR NOT CONCORD_SDPA_INCLUDE_DIR)
        message(STATUS "bench_sdp_ch2_vs_sdpa: SDPA's library not found (apt-get install libsdpa-dev), not built")
        continue()
      endif()
    endif()
    add_executable(bench_${stem} ${src})
    target_link_libraries(bench_${stem} PRIVATE concord::problems concord::online concord::design
                          benchmark::benchmark concord_warnings)
    target_compile_definitions(bench_${stem} PRIVATE CONCORD_DATA_DIR="${CONCORD_DATA_DIR}"
                               CONCORD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    if(stem STREQUAL "sdp_ch2_vs_sdpa")
      # SDPA's own headers are not -Wextra clean: include them as SYSTEM. Its
      # MUMPS and BLAS are the shared ones Ipopt uses, so both solvers run on
      # the same linear algebra.
      target_include_directories(bench_${stem} SYSTEM PRIVATE ${CONCORD_SDPA_INCLUDE_DIR})
      target_link_libraries(bench_${stem} PRIVATE ${CONCORD_SDPA_LIBRARY} dmumps_seq mumps_common_seq mpiseq_seq
                            pord_seq lapack blas gfortran Threads::Threads)
    endif()
  endforeach()
endif()

# ---- install and package -------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS concord_io concord_mat concord_models concord_gains concord_design concord_online concord_problems
        EXPORT concordTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS concord RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET concord-mpi)
  install(TARGETS concord_distributed LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS concord-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
foreach(m io mat models gains design online problems)
  install(DIRECTORY ${m}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/problems/data)
  install(DIRECTORY problems/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/concord/problems)
endif()
# The examples (sources and their gains files): tests/install builds one from here.
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/concord/examples)
install(EXPORT concordTargets NAMESPACE concord:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
configure_package_config_file(cmake/concordConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/concordConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/concordConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/concordConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/concordConfigVersion.cmake
              cmake/FindConcordSuiteSparse.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
