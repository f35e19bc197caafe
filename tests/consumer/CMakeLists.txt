# A consumer project outside the pickcube build. Configure it against an installed prefix:
#
#   cmake -S tests/consumer -B build/consumer -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build/consumer && build/consumer/consumer_shared && build/consumer/consumer_static
#
# (scripts/test-c.sh does this, and also builds main.c with pkg-config.)
cmake_minimum_required(VERSION 3.13)
project(pickcube_consumer C)

find_package(pickcube 0.1 CONFIG REQUIRED)
message(STATUS "found pickcube ${pickcube_VERSION} in ${pickcube_DIR}")

add_executable(consumer_shared main.c)
target_link_libraries(consumer_shared PRIVATE pickcube::pickcube)

add_executable(consumer_static main.c)
target_link_libraries(consumer_static PRIVATE pickcube::pickcube_static)
