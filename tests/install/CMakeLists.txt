# A consumer of the installed package: find_package(concord), link
# concord::online (the embeddable runtime) and concord::models.
cmake_minimum_required(VERSION 3.22)
project(concord_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(concord REQUIRED)
add_executable(concord_consumer main.cc)
target_link_libraries(concord_consumer PRIVATE concord::online concord::models)
