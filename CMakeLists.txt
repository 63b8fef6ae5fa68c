cmake_minimum_required(VERSION 3.25)
project(shakedem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHAKEDEM_BUILD_TESTS "Build the tests" ON)
option(SHAKEDEM_BUILD_BENCH "Build the benchmarks" ON)
option(SHAKEDEM_WERROR "Treat warnings as errors" OFF)

# sqrt needs no errno: the compiler may then inline it and vectorize loops
# that call it. Results are unchanged (IEEE sqrt is correctly rounded either way).
# -fopenmp-simd: "#pragma omp simd" marks loops to vectorize (no OpenMP runtime).
add_compile_options(-fno-math-errno -fopenmp-simd)

find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# OpenMP for the deterministic parallel force loop and integrators
# (SimulationOptions::threads); with g++ it is libgomp, part of the compiler.
find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

# Warnings for everything built here.
add_library(shakedem_warnings INTERFACE)
target_compile_options(shakedem_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${SHAKEDEM_WERROR}>:-Werror>)

# Version from git describe, for reports.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE SHAKEDEM_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SHAKEDEM_GIT_DESCRIBE)
  set(SHAKEDEM_GIT_DESCRIBE "unknown")
endif()

# The gnuplot scripts plots/*.gp, compiled into the library (see
# src/shakedem/io/gnuplot.hpp): the program finds them wherever it runs.
file(GLOB SHAKEDEM_PLOT_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/plots/*.gp)
string(REPLACE ";" "|" SHAKEDEM_PLOT_SCRIPT_ARG "${SHAKEDEM_PLOT_SCRIPTS}")
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/generated/plot_scripts.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/generated/plot_scripts.cpp "-DSCRIPTS=${SHAKEDEM_PLOT_SCRIPT_ARG}"
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_plot_scripts.cmake
  DEPENDS ${SHAKEDEM_PLOT_SCRIPTS} ${CMAKE_SOURCE_DIR}/cmake/embed_plot_scripts.cmake
  COMMENT "Embedding plots/*.gp"
  VERBATIM)

add_library(shakedem
  src/shakedem/contact/model.cpp
  src/shakedem/contact/chain.cpp
  src/shakedem/integrate/gear5.cpp
  src/shakedem/contact/restitution_theory.cpp
  src/shakedem/experiment/collision.cpp
  src/shakedem/experiment/onset.cpp
  src/shakedem/experiment/bed.cpp
  src/shakedem/io/scenario.cpp
  src/shakedem/io/onset_table.cpp
  src/shakedem/experiment/sweep.cpp
  src/shakedem/experiment/time_series.cpp
  src/shakedem/io/experiment_data.cpp
  src/shakedem/io/frames_csv.cpp
  src/shakedem/io/gnuplot.cpp
  src/shakedem/io/plot.cpp
  src/shakedem/io/run_summary.cpp
  src/shakedem/io/vtk.cpp
  ${CMAKE_BINARY_DIR}/generated/plot_scripts.cpp
)
target_include_directories(shakedem PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(shakedem PUBLIC fmt::fmt Threads::Threads OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus shakedem_warnings)
target_compile_definitions(shakedem PUBLIC SHAKEDEM_VERSION="${PROJECT_VERSION}"
                                           SHAKEDEM_GIT_DESCRIBE="${SHAKEDEM_GIT_DESCRIBE}")

add_executable(shakedem_cli apps/shakedem.cpp apps/commands.cpp apps/report.cpp)
set_target_properties(shakedem_cli PROPERTIES OUTPUT_NAME shakedem)
target_link_libraries(shakedem_cli PRIVATE shakedem CLI11::CLI11 shakedem_warnings)

if(SHAKEDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHAKEDEM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
