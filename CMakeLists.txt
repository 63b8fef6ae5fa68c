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
option(SHAKEDEM_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the preset fuzz)" OFF)
option(SHAKEDEM_BUILD_PYTHON "Build the Python module (python/; pybind11)" ON)
option(SHAKEDEM_WITH_MPI "Share sweeps and state grids among the ranks of mpirun (OpenMPI; when found)" ON)
option(SHAKEDEM_CCACHE "Compile through ccache when found" ON)

# ccache: a build, a fresh clone or a CI run on this machine reuses the objects
# of earlier ones (the cache is ~/.cache/ccache). Off with -DSHAKEDEM_CCACHE=OFF;
# a launcher given on the command line (-DCMAKE_CXX_COMPILER_LAUNCHER=...) wins.
if(SHAKEDEM_CCACHE AND NOT DEFINED CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(SHAKEDEM_CCACHE_PROGRAM ccache)
  if(SHAKEDEM_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${SHAKEDEM_CCACHE_PROGRAM})
    message(STATUS "shakedem: compiling through ${SHAKEDEM_CCACHE_PROGRAM}")
  endif()
endif()

# sqrt needs no errno: the compiler may then inline it and vectorize loops
# that call it. Results are unchanged (IEEE sqrt is correctly rounded either way).
# -fopenmp-simd: "#pragma omp simd" marks loops to vectorize (no OpenMP runtime).
# -ffp-contract=off: a * b + c stays a multiply and an add, never one fused
# instruction. Baseline x86-64 has no FMA; the AVX-512 version of the pair
# forces (engine/loops/pair_kernel.hpp) has, and GCC would fuse there, so its
# bits would differ from the baseline's.
add_compile_options(-fno-math-errno -fopenmp-simd -ffp-contract=off)
# GCC's generic tuning loads the lanes of an indexed access one by one; the
# pair forces read every grain of a pair through its index, and with the
# gather instructions their AVX2 and AVX-512 versions take half the
# instructions (bench/RESULTS.md section 10). Only code built for those
# instruction sets has gathers; the values loaded are the same.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-mtune-ctrl=use_gather_2parts,use_gather_4parts,use_gather)
endif()

find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)  # crc32 of checkpoint files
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

# One library target per layer, lowest first; a layer links only the ones
# below it and no source includes a higher one (tests/unit_layers_test.cpp):
#   base < model < geometry < engine < observe < experiment < io < apps/.
set(SD ${CMAKE_SOURCE_DIR}/src/shakedem)

# base: vectors, errors and units, atomic files.
add_library(shakedem_base INTERFACE)
target_include_directories(shakedem_base INTERFACE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(shakedem_base INTERFACE fmt::fmt ZLIB::ZLIB)
# The version in one generated source (base/version.hpp): a new commit recompiles it alone.
configure_file(${CMAKE_SOURCE_DIR}/cmake/version.cpp.in ${CMAKE_BINARY_DIR}/generated/version.cpp @ONLY)

# model: materials, contact laws, restitution theory.
set(SHAKEDEM_MODEL_SOURCES ${SD}/model/model.cpp ${SD}/model/restitution_theory.cpp
                           ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_library(shakedem_model STATIC ${SHAKEDEM_MODEL_SOURCES})
target_link_libraries(shakedem_model PUBLIC shakedem_base PRIVATE shakedem_warnings)

# geometry: walls and drives.
add_library(shakedem_geometry INTERFACE)
target_link_libraries(shakedem_geometry INTERFACE shakedem_model)

# engine: state, neighbour search, force loops, integrators, the simulation.
set(SHAKEDEM_ENGINE_SOURCES ${SD}/engine/loops/chain.cpp ${SD}/engine/integrate/gear5.cpp)
add_library(shakedem_engine STATIC ${SHAKEDEM_ENGINE_SOURCES})
target_link_libraries(shakedem_engine PUBLIC shakedem_geometry Threads::Threads OpenMP::OpenMP_CXX
                                      PRIVATE shakedem_warnings)

# observe: what is measured on a running simulation (frames, observables).
add_library(shakedem_observe INTERFACE)
target_link_libraries(shakedem_observe INTERFACE shakedem_engine)

# experiment: one folder per experiment (collision, column, bed).
set(SHAKEDEM_EXPERIMENT_SOURCES
  ${SD}/experiment/collision/collision.cpp
  ${SD}/experiment/column/onset.cpp
  ${SD}/experiment/column/time_series.cpp
  ${SD}/experiment/bed/bed.cpp
  ${SD}/experiment/bed/settle.cpp
  ${SD}/experiment/bed/pictures.cpp
  ${SD}/experiment/states/states.cpp)
add_library(shakedem_experiment STATIC ${SHAKEDEM_EXPERIMENT_SOURCES})
target_link_libraries(shakedem_experiment PUBLIC shakedem_observe PRIVATE shakedem_warnings)

# io: scenario files, tables, sweeps, figures, ParaView, reports' data.
set(SHAKEDEM_IO_SOURCES
  ${SD}/io/scenario.cpp
  ${SD}/io/collision_table.cpp
  ${SD}/io/onset_table.cpp
  ${SD}/io/sweep.cpp
  ${SD}/io/point_pool.cpp
  ${SD}/io/lammps_export.cpp
  ${SD}/io/experiment_data.cpp
  ${SD}/io/frames_csv.cpp
  ${SD}/io/gnuplot.cpp
  ${SD}/io/plot.cpp
  ${SD}/io/run_summary.cpp
  ${SD}/io/states_table.cpp
  ${SD}/io/surface_csv.cpp
  ${SD}/io/vtk.cpp
  ${CMAKE_BINARY_DIR}/generated/plot_scripts.cpp)
add_library(shakedem_io STATIC ${SHAKEDEM_IO_SOURCES})
target_link_libraries(shakedem_io PUBLIC shakedem_experiment PRIVATE tomlplusplus::tomlplusplus shakedem_warnings)
# Everything below apps/, for the program, the tests and the benchmarks.
add_library(shakedem INTERFACE)
target_link_libraries(shakedem INTERFACE shakedem_io)

# apps: the subcommands (a library, for the program and the command-line fuzz target).
set(SHAKEDEM_APPS_SOURCES)
foreach(f entry option_errors option_bounds magnitudes commands commands_run commands_bed commands_collision commands_states
          commands_export report report_bed report_collision report_states)
  list(APPEND SHAKEDEM_APPS_SOURCES ${CMAKE_SOURCE_DIR}/apps/${f}.cpp)
endforeach()
add_library(shakedem_apps STATIC ${SHAKEDEM_APPS_SOURCES})
target_link_libraries(shakedem_apps PUBLIC shakedem CLI11::CLI11 PRIVATE shakedem_warnings)
# The libraries are position-independent code, so that the Python module links
# them as they are (python/CMakeLists.txt) instead of compiling src/ again.
# -fno-semantic-interposition: no library function is replaced at load time (the
# program links them statically, the module keeps their symbols inside), so the
# compiler may inline and call them directly, as without -fPIC.
foreach(lib shakedem_model shakedem_engine shakedem_experiment shakedem_io shakedem_apps)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()
add_executable(shakedem_cli apps/shakedem.cpp)
set_target_properties(shakedem_cli PROPERTIES OUTPUT_NAME shakedem)
target_link_libraries(shakedem_cli PRIVATE shakedem_apps shakedem_warnings)
# MPI (io/point_pool.cpp): the program shares its points among the ranks of mpirun or srun.
# The program alone: it compiles io/point_pool.cpp once more with MPI, and its object
# stands in for the one of libshakedem_io.a, which has none. Everything else (the tests,
# the benchmarks, the fuzz targets, the Python module), and the program without MPI (not
# found, SHAKEDEM_WITH_MPI=OFF, the sanitizer and fuzz builds), is one process and its threads.
if(SHAKEDEM_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    target_sources(shakedem_cli PRIVATE ${SD}/io/point_pool.cpp)
    target_compile_definitions(shakedem_cli PRIVATE SHAKEDEM_WITH_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
    target_link_libraries(shakedem_cli PRIVATE MPI::MPI_CXX)
    message(STATUS "shakedem: MPI sweeps on (${MPI_CXX_LIBRARIES})")
  else()
    set(SHAKEDEM_WITH_MPI OFF)
    message(STATUS "shakedem: MPI not found; sweeps use the threads of one process")
  endif()
endif()

if(SHAKEDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHAKEDEM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SHAKEDEM_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SHAKEDEM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
