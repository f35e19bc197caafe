# The C conformance tests as a CMake project over an installed pickcube (CTest). The full
# matrix (C99/C11, C++17, shared/static, ASan+UBSan, valgrind) is scripts/test-c.sh; this
# project is for IDEs and for running one test quickly:
#
#   cmake -S tests/c -B build/ctest -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build/ctest && ctest --test-dir build/ctest --output-on-failure
cmake_minimum_required(VERSION 3.13)
project(pickcube_conformance C CXX)

find_package(pickcube CONFIG REQUIRED)
find_package(Threads REQUIRED)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

enable_testing()

set(PICKCUBE_C_TESTS test_api test_picks test_bad_input test_threads test_snap)
foreach(test ${PICKCUBE_C_TESTS})
  foreach(kind shared static)
    if(kind STREQUAL "shared")
      set(lib pickcube::pickcube)
    else()
      set(lib pickcube::pickcube_static)
    endif()
    add_executable(${test}_${kind} ${test}.c)
    target_compile_options(${test}_${kind} PRIVATE -Wall -Wextra -Werror -pedantic)
    target_link_libraries(${test}_${kind} PRIVATE ${lib} Threads::Threads m)
    add_test(NAME ${test}_${kind} COMMAND ${test}_${kind})
  endforeach()
endforeach()

add_executable(test_cxx_shared test_cxx.cpp)
target_compile_options(test_cxx_shared PRIVATE -Wall -Wextra -Werror -pedantic)
target_link_libraries(test_cxx_shared PRIVATE pickcube::pickcube)
add_test(NAME test_cxx_shared COMMAND test_cxx_shared)
