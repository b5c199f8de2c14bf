cmake_minimum_required(VERSION 3.25)
project(ehss-lab VERSION 0.1.0
        DESCRIPTION "Energy-saving electro-hydraulic servo test rig: simulator and console"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(EHSS_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(EHSS_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(EHSS_BUILD_GUI "Build the Qt GUI (ui/ and ehss-lab)" ON)
option(EHSS_BUILD_TESTS "Build the tests" ON)
option(EHSS_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; the fuzz preset)" OFF)

add_library(ehss_warnings INTERFACE)
target_compile_options(ehss_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${EHSS_WERROR}>:-Werror>)
if(EHSS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EHSS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EHSS_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  # Every library gets coverage instrumentation and the sanitizers; only the harnesses link
  # libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(NLopt 2.7 REQUIRED)  # rig calibration (core/calibrate)
find_package(ZLIB REQUIRED)  # MAT files are checked (compressed variables inflated) before matio reads them
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)

if(EHSS_BUILD_GUI OR EHSS_BUILD_TESTS)
  set(_qt_components Core Test)
  if(EHSS_BUILD_GUI)
    list(APPEND _qt_components Gui Widgets Charts Svg LinguistTools)
  endif()
  find_package(Qt6 6.4 REQUIRED COMPONENTS ${_qt_components})
endif()

# The Python package `ehss` (python/): Debian's interpreter (/usr/bin/python3, with Debian's
# numpy and pytest), not whichever python3 comes first on PATH, and pybind11 (pybind11-dev).
option(EHSS_BUILD_PYTHON "Build the Python package ehss (python/; needs pybind11 and the Python 3 headers)" ON)
set(EHSS_PYTHON OFF)
if(EHSS_BUILD_PYTHON AND NOT EHSS_FUZZ)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter of the ehss package and its tests")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(EHSS_PYTHON ON)
  else()
    message(STATUS "Python package ehss not built: pybind11 or the Python 3 headers not found (packaging/install-deps.sh)")
  endif()
endif()

set(EHSS_RESOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/resources)

add_subdirectory(core)
if(EHSS_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ui/CMakeLists.txt)
  add_subdirectory(ui)
endif()
if(EHSS_FUZZ)
  # The harnesses need the core libraries only: no executables, no package.
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(app)
  add_subdirectory(packaging)
endif()

if(EHSS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# After tests/ (enable_testing) so the package's pytest suite registers with ctest.
if(EHSS_PYTHON)
  add_subdirectory(python)
endif()
