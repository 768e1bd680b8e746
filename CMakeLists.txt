cmake_minimum_required(VERSION 3.22)
project(perilune VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Every library is position-independent, so the Python extension (python/) links the same
# objects as the CLI; no semantic interposition keeps the optimiser free to inline across
# functions as in a plain executable (same code, same floating point).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

option(PERILUNE_WERROR "Treat compiler warnings as errors" OFF)
option(PERILUNE_NATIVE "Optimize for the build machine's CPU (not portable)" OFF)
option(PERILUNE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PERILUNE_TSAN "Build with ThreadSanitizer (preset tsan)" OFF)
option(PERILUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PERILUNE_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(PERILUNE_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; preset fuzz)" OFF)
option(PERILUNE_PYTHON_MODULE "Build the Python extension perilune._core (pybind11)" ON)

set(PERILUNE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion-null)
if(PERILUNE_WERROR)
  list(APPEND PERILUNE_WARNINGS -Werror)
endif()
if(PERILUNE_NATIVE)
  add_compile_options(-march=native)
endif()
if(PERILUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PERILUNE_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  # The gravity kernel's target_clones resolver (an ifunc) runs while the loader relocates,
  # before ThreadSanitizer's runtime is up, and crashes there: the TSan build takes the
  # baseline kernel only.
  add_compile_definitions(PERILUNE_NO_CLONES)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)

# The repository root is compiled in so the data-path lookup can find <repo>/data and
# <repo>/../shared/data without configuration.
set(PERILUNE_SOURCE_ROOT "${CMAKE_SOURCE_DIR}")

add_subdirectory(engine)
add_subdirectory(models)
add_subdirectory(io)
add_subdirectory(campaigns)
add_subdirectory(kinds)
add_subdirectory(bench/machine)  # perilune bench's sections: built with the command, not with the benches
add_subdirectory(apps)
if(PERILUNE_PYTHON_MODULE)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)

if(PERILUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PERILUNE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PERILUNE_FUZZ)
  add_subdirectory(fuzz)
endif()
