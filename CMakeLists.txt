cmake_minimum_required(VERSION 3.25)
project(freeflight VERSION 0.1.0 LANGUAGES C CXX)

# ---- build configuration ------------------------------------------------------------------------
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Release by default; the extra configuration "asan" builds with address and undefined sanitizers.
set(freeflight_build_types Release Debug RelWithDebInfo asan)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type: ${freeflight_build_types}" FORCE)
endif()
set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS ${freeflight_build_types})
set(CMAKE_CXX_FLAGS_ASAN "-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
    CACHE STRING "C++ flags of the asan configuration" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)
mark_as_advanced(CMAKE_CXX_FLAGS_ASAN CMAKE_EXE_LINKER_FLAGS_ASAN CMAKE_SHARED_LINKER_FLAGS_ASAN)

option(FREEFLIGHT_TESTS "Build the GoogleTest suites" ON)
option(FREEFLIGHT_BENCH "Build the benchmark programs under bench/" ON)
option(FREEFLIGHT_FUZZ "Build the libFuzzer target of the case loader (needs clang)" OFF)

add_compile_options(-Wall -Wextra)

# ---- dependencies (all from Debian's packages; see scripts/install-deps.sh) ----------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS C CXX)
set(HDF5_PREFER_PARALLEL ON)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR
    "freeflight needs a parallel (MPI) build of HDF5, but the HDF5 found at '${HDF5_INCLUDE_DIRS}' is serial.\n"
    "On Debian install libhdf5-openmpi-dev (scripts/install-deps.sh does), then configure a fresh build folder.")
endif()
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
if(FREEFLIGHT_TESTS)
  find_package(GTest REQUIRED)
endif()
if(FREEFLIGHT_BENCH)
  find_package(benchmark REQUIRED)
endif()

# ---- version with the git hash, refreshed at every build -----------------------------------------
set(FREEFLIGHT_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(freeflight_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${FREEFLIGHT_GENERATED_DIR}/freeflight/version.hpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${FREEFLIGHT_GENERATED_DIR}/freeflight/version.hpp
  COMMENT "Refreshing the version header")

# ---- modules: one library each; the link list is the module's "may touch" rule --------------------
if(FREEFLIGHT_FUZZ)
  # Everything in this tree is instrumented for libFuzzer and the sanitizers; build it in a folder of
  # its own (scripts/test.sh uses build-fuzz/).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FREEFLIGHT_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)

if(FREEFLIGHT_TESTS OR FREEFLIGHT_FUZZ)
  enable_testing()
endif()
if(FREEFLIGHT_TESTS)
  add_subdirectory(tests)
endif()
if(FREEFLIGHT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(FREEFLIGHT_BENCH)
  add_subdirectory(bench)
endif()
