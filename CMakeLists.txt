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
set(CONCORD_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
    CACHE PATH "Public accuracy suites (SDPLIB, CAREX/DAREX, Maros-Meszaros); see tests/data/README.md")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# ---- dependencies --------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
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
if(CONCORD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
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

concord_module(models PUBLIC_DEPS Eigen3::Eigen PRIVATE_DEPS Boost::headers)
concord_module(design PUBLIC_DEPS concord::models Eigen3::Eigen
               PRIVATE_DEPS PkgConfig::IPOPT NLopt::nlopt Ceres::ceres)
concord_module(online PUBLIC_DEPS concord::models Eigen3::Eigen
               PRIVATE_DEPS SuiteSparse::CHOLMOD SuiteSparse::LDL SuiteSparse::AMD)
# Calls between the online library's own functions (the per-step hot path)
# need not go through the PLT: nothing interposes them.
target_compile_options(concord_online PRIVATE -fno-semantic-interposition)
concord_module(problems PUBLIC_DEPS concord::models concord::design concord::online nlohmann_json::nlohmann_json
               PRIVATE_DEPS concord_yaml_cpp Boost::headers)
target_compile_definitions(concord_problems PRIVATE CONCORD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# ---- the command-line tool -----------------------------------------------
file(GLOB concord_tool_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tools/concord/*.cc")
add_executable(concord ${concord_tool_srcs})
target_link_libraries(concord PRIVATE concord::problems concord::design concord::online CLI11::CLI11
                      nlohmann_json::nlohmann_json concord_yaml_cpp concord_warnings)

# ---- examples ------------------------------------------------------------
file(GLOB concord_example_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cc")
foreach(src IN LISTS concord_example_srcs)
  get_filename_component(stem ${src} NAME_WE)
  add_executable(example_${stem} ${src})
  target_link_libraries(example_${stem} PRIVATE concord::problems concord::online concord::design concord_warnings)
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
  target_link_libraries(concord_test_support PUBLIC Eigen3::Eigen GTest::gtest concord_warnings)
  target_compile_definitions(concord_test_support PUBLIC
    CONCORD_DATA_DIR="${CONCORD_DATA_DIR}"
    CONCORD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    CONCORD_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    CONCORD_TOOL="$<TARGET_FILE:concord>")
  foreach(src IN LISTS concord_test_srcs)
    file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}/tests" "${src}")
    get_filename_component(dir "${rel}" DIRECTORY)
    if(dir MATCHES "^install")
      continue()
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
    gtest_discover_tests(${tgt} TEST_PREFIX "${dir}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()

  # tests/install: install into a scratch prefix, then build and run a consumer project.
  add_test(NAME install.consumer_project
           COMMAND ${CMAKE_COMMAND}
             -DCONCORD_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}
             -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/tests/install
             -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
             -DCONFIG=$<CONFIG>
             -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/RunInstallTest.cmake)
  set_tests_properties(install.consumer_project PROPERTIES TIMEOUT 900)
endif()

# ---- benchmarks ----------------------------------------------------------
if(CONCORD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB concord_bench_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc")
  # bench/sdp_ch2_vs_sdpa.cc times SDPA's library (Debian libsdpa-dev, a
  # benchmark-only dependency, bench/README.md): built only when it is there.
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
install(TARGETS concord_models concord_design concord_online concord_problems
        EXPORT concordTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS concord RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(m models design online problems)
  install(DIRECTORY ${m}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/problems/data)
  install(DIRECTORY problems/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/concord/problems)
endif()
install(EXPORT concordTargets NAMESPACE concord:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
configure_package_config_file(cmake/concordConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/concordConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/concordConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/concordConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/concordConfigVersion.cmake
              cmake/FindConcordSuiteSparse.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
