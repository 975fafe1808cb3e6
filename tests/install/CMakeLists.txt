# A consumer of the installed package: find_package(concord), then build one of
# the examples an embedding user writes (CONCORD_EXAMPLE; cmake/RunInstallTest.cmake
# passes the installed copy of examples/chapter6_zbf_qp.cc) linking
# concord::online and concord::models only — no problems, design, yaml-cpp or
# optimisation library.
cmake_minimum_required(VERSION 3.22)
project(concord_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CONCORD_EXAMPLE "${CMAKE_CURRENT_LIST_DIR}/../../examples/chapter6_zbf_qp.cc"
    CACHE FILEPATH "the example program to build")
find_package(concord REQUIRED)
add_executable(concord_consumer ${CONCORD_EXAMPLE})
target_link_libraries(concord_consumer PRIVATE concord::online concord::models)
