# The Python module `shakedem` (README: "From Python"): the package
# python/shakedem/ (pure Python: the commands as functions, scenarios as dicts)
# around the extension shakedem._core (python/src/core.cpp: the program's
# commands in-process, and the engine's Simulation with numpy views).
#
# The extension links the project's libraries, which are position-independent
# code for it (CMakeLists.txt); their symbols stay inside it (--exclude-libs).
# Debian's interpreter, for which its numpy, pytest and pybind11 are packaged
# (not another python3 that PATH may find first).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

pybind11_add_module(shakedem_python MODULE NO_EXTRAS src/core.cpp)
target_include_directories(shakedem_python PRIVATE ${CMAKE_SOURCE_DIR}/apps)
target_link_libraries(shakedem_python PRIVATE shakedem_apps shakedem_warnings)
target_link_options(shakedem_python PRIVATE -Wl,--exclude-libs,ALL)
set(SHAKEDEM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set_target_properties(shakedem_python PROPERTIES OUTPUT_NAME _core
                                                 LIBRARY_OUTPUT_DIRECTORY ${SHAKEDEM_PYTHON_DIR}/shakedem)
# The package's Python files beside the extension: PYTHONPATH=build/release/python.
file(GLOB SHAKEDEM_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shakedem/*.py)
foreach(f IN LISTS SHAKEDEM_PY_FILES)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${SHAKEDEM_PYTHON_DIR}/shakedem/${name} COPYONLY)
endforeach()
add_custom_target(python DEPENDS shakedem_python)

if(SHAKEDEM_BUILD_TESTS)
  # pytest, with the program beside it (the tests compare the two).
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES LABELS "python" TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${SHAKEDEM_PYTHON_DIR};SHAKEDEM_CLI=$<TARGET_FILE:shakedem_cli>;SHAKEDEM_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;XDG_CACHE_HOME=${CMAKE_BINARY_DIR}/test-cache")
endif()
