cmake_minimum_required(VERSION 3.16)
project(CGAL_Polycube VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(POLYCUBE_BUILD_EXAMPLES "Build the examples" ON)
option(POLYCUBE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(POLYCUBE_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" OFF)
option(POLYCUBE_USE_TBB "Use TBB when it is found" ON)
option(POLYCUBE_USE_CCACHE "Use ccache when it is found" ON)

if(POLYCUBE_USE_CCACHE)
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  endif()
endif()

find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED)
include(CGAL_Eigen3_support)
if(NOT TARGET CGAL::Eigen3_support)
  message(FATAL_ERROR "CGAL Polycube requires Eigen 3.3 or later (Debian: libeigen3-dev)")
endif()
if(POLYCUBE_USE_TBB)
  find_package(TBB QUIET)
  include(CGAL_TBB_support)
endif()

# TetGen (Debian libtet1.5-dev) has no CMake config.
find_path(TETGEN_INCLUDE_DIR tetgen.h)
find_library(TETGEN_LIBRARY NAMES tet tetgen)
if(NOT TETGEN_INCLUDE_DIR OR NOT TETGEN_LIBRARY)
  message(FATAL_ERROR "TetGen not found (Debian: libtet1.5-dev); run scripts/install-dependencies.sh")
endif()

# --- header-only part -------------------------------------------------------
add_library(Polycube INTERFACE)
add_library(CGAL_Polycube::Polycube ALIAS Polycube)
target_include_directories(Polycube INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(Polycube INTERFACE CGAL::CGAL CGAL::Eigen3_support)
if(TARGET CGAL::TBB_support)
  target_link_libraries(Polycube INTERFACE CGAL::TBB_support)
endif()
# g++ 12 prints a false -Wmaybe-uninitialized from inside Boost's BK max-flow header.
target_compile_options(Polycube INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

# --- compiled part: the TetGen wrapper and the polycut command ---------------
add_subdirectory(src)

if(POLYCUBE_BUILD_EXAMPLES)
  add_subdirectory(examples/Polycube)
endif()
if(POLYCUBE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test/Polycube)
endif()
if(POLYCUBE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# --- documentation -------------------------------------------------------------
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  add_custom_target(doc
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/doc
    COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/doc/Polycube
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/doc -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_doxygen.cmake
    COMMENT "Building the Doxygen manual in ${CMAKE_CURRENT_BINARY_DIR}/doc/html"
    VERBATIM)
endif()

# --- install + package config ---------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/CGAL DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS Polycube Polycube_tetgen EXPORT CGAL_PolycubeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS polycut RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT CGAL_PolycubeTargets NAMESPACE CGAL_Polycube::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/CGAL_Polycube)
configure_package_config_file(cmake/CGAL_PolycubeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/CGAL_PolycubeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/CGAL_Polycube)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/CGAL_PolycubeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/CGAL_PolycubeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/CGAL_PolycubeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/CGAL_Polycube)
