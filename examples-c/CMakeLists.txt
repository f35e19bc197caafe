# pickcube examples, built the way a user builds against an installed pickcube:
#
#   bash scripts/install.sh build/prefix
#   cmake -S examples-c -B build/examples -DCMAKE_PREFIX_PATH=$PWD/build/prefix
#   cmake --build build/examples
#
# Targets:
#   minimal         C99, pickcube only (the example the README quotes)
#   openmesh_pick   C++17, OpenMesh: pick queries on OBJ/OFF/STL/PLY files
#   glfw_viewer     C99, GLFW + OpenGL 2.1: interactive picking viewer (scriptable)
#   freecad_snap    C++17, GLFW + OpenGL 2.1: FreeCAD-Draft-style snapping demo (scriptable)
#
# OpenMesh and GLFW are optional: their examples are skipped (with a message) when missing.
cmake_minimum_required(VERSION 3.13)
project(pickcube_examples C CXX)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra)
endif()

find_package(pickcube 0.1 CONFIG REQUIRED)
message(STATUS "pickcube ${pickcube_VERSION} from ${pickcube_DIR}")

# --- minimal: no dependency but pickcube -----------------------------------------------------
add_executable(minimal minimal.c)
target_link_libraries(minimal PRIVATE pickcube::pickcube m)

# --- openmesh_pick ---------------------------------------------------------------------------
find_package(OpenMesh CONFIG QUIET)
if(TARGET OpenMeshCore)
  set(PICKCUBE_OPENMESH OpenMeshCore)
else()
  # Distributions without the CMake package: find the library and headers by name.
  find_library(OPENMESH_CORE_LIBRARY NAMES OpenMeshCore)
  find_path(OPENMESH_INCLUDE_DIR OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh)
  if(OPENMESH_CORE_LIBRARY AND OPENMESH_INCLUDE_DIR)
    add_library(pickcube_openmesh INTERFACE)
    target_link_libraries(pickcube_openmesh INTERFACE ${OPENMESH_CORE_LIBRARY})
    target_include_directories(pickcube_openmesh INTERFACE ${OPENMESH_INCLUDE_DIR})
    set(PICKCUBE_OPENMESH pickcube_openmesh)
  endif()
endif()

# Shared support code of the examples: bitmap font, PNG writer, camera, script reader.
add_library(demo_support STATIC common/demo_support.c)
target_include_directories(demo_support PUBLIC common)
target_link_libraries(demo_support PUBLIC m)

if(PICKCUBE_OPENMESH)
  add_executable(openmesh_pick openmesh_pick.cpp common/mesh_loader.cpp)
  target_include_directories(openmesh_pick PRIVATE common)
  target_compile_definitions(openmesh_pick PRIVATE _USE_MATH_DEFINES)
  target_link_libraries(openmesh_pick PRIVATE pickcube::pickcube ${PICKCUBE_OPENMESH})
else()
  message(WARNING "OpenMesh not found (Debian: apt-get install libopenmesh-dev): "
                  "openmesh_pick and mesh files in freecad_snap are skipped")
endif()

# --- windowed examples -----------------------------------------------------------------------
set(OpenGL_GL_PREFERENCE LEGACY)
find_package(OpenGL)
find_package(glfw3 3.3 CONFIG QUIET)
if(TARGET glfw AND TARGET OpenGL::GL)
  target_link_libraries(demo_support PUBLIC glfw OpenGL::GL)

  add_executable(glfw_viewer glfw_viewer.c)
  target_link_libraries(glfw_viewer PRIVATE pickcube::pickcube demo_support)

  if(PICKCUBE_OPENMESH)
    add_executable(freecad_snap freecad_snap.cpp common/mesh_loader.cpp)
    target_compile_definitions(freecad_snap PRIVATE PICKCUBE_WITH_OPENMESH=1 _USE_MATH_DEFINES)
    target_link_libraries(freecad_snap PRIVATE ${PICKCUBE_OPENMESH})
  else()
    add_executable(freecad_snap freecad_snap.cpp)
  endif()
  target_link_libraries(freecad_snap PRIVATE pickcube::pickcube demo_support)
else()
  message(WARNING "GLFW 3.3 or OpenGL not found (Debian: apt-get install libglfw3-dev "
                  "libgl-dev): glfw_viewer and freecad_snap are skipped")
endif()
