cmake_minimum_required(VERSION 3.18)
project(bonnet VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BONNET_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BONNET_BUILD_TESTS "Build the Catch2 test suite" ON)
# The learning stages (train-vae, sample) need LibTorch. The sanitizer build of the CI turns
# them off: LibTorch is not built with the sanitizers, and its three files cost ~1 min there.
option(BONNET_WITH_LEARN "Build train-vae and sample (LibTorch)" ON)
# The libFuzzer harnesses of tests/fuzz (clang only; bench/fuzz.sh configures and runs them).
# Everything is built with the fuzzer's coverage and the sanitizers; stages and tests are not.
option(BONNET_FUZZ "Build only the fuzz harnesses (clang, libFuzzer + ASan + UBSan)" OFF)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports -Wmaybe-uninitialized inside libstdc++'s allocator and std::function
  # (reached through CLI11 and OpenMesh); the diagnostics point at system headers and are
  # known false positives, so they would only hide real warnings.
  add_compile_options(-Wno-maybe-uninitialized)
endif()
if(BONNET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(BONNET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BONNET_FUZZ needs clang (CXX=clang++ CC=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)  # GIFTI and .gii.gz
find_package(CGAL REQUIRED)  # self-intersection test of eval/validity.h only
if(BONNET_WITH_LEARN)
  find_package(Torch REQUIRED)  # Debian's libtorch-dev (CPU)
endif()
# SuiteSparse 5 on Debian ships no CMake package: find CHOLMOD directly.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
# ARPACK-NG (shift-invert Lanczos for the spin flow's eigen solves, --eigensolver arpack).
find_path(ARPACK_INCLUDE_DIR arpack.hpp PATH_SUFFIXES arpack REQUIRED)
find_library(ARPACK_LIBRARY arpack REQUIRED)

include(cmake/CgalData.cmake)

# Eigen, OpenMesh and nlohmann-json are parsed by nearly every file: bonnet_common and the tests
# precompile them (the stages reuse bonnet_common's), which cuts a clean Release build from
# 5 min 44 s to 4 min 47 s on 2 cores.
set(BONNET_PRECOMPILED_HEADERS <vector> <string> <Eigen/Core> <Eigen/Dense> <Eigen/Sparse>
    <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh> <nlohmann/json.hpp>)

add_subdirectory(common)
if(BONNET_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(stages)
if(BONNET_WITH_LEARN)
  add_executable(bonnet-bench-gemm bench/gemm/main.cpp)  # the GEMM peak bench_vae.sh compares to
  target_link_libraries(bonnet-bench-gemm PRIVATE bonnet_learn)
endif()
# `cmake --build build --target bench` prints the speed and memory figures.
add_custom_target(bench
  COMMAND bash ${CMAKE_SOURCE_DIR}/bench/bench_remesh.sh ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR}
  COMMAND bash ${CMAKE_SOURCE_DIR}/bench/bench_param.sh ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR}
  COMMAND bash ${CMAKE_SOURCE_DIR}/bench/bench_raster.sh ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR}
  COMMAND bash ${CMAKE_SOURCE_DIR}/bench/bench_recon.sh ${CMAKE_BINARY_DIR}/bin ${BONNET_MESH_DIR} ${CMAKE_SOURCE_DIR}/../shared/data/teeth
  COMMAND bash ${CMAKE_SOURCE_DIR}/bench/bench_vae.sh ${CMAKE_BINARY_DIR}/bin 3 ${BONNET_MESH_DIR}
  DEPENDS bonnet-train-vae bonnet-bench-gemm bonnet-stack bonnet-generate-family bonnet-remesh bonnet-conformal-map bonnet-align bonnet-rasterize-to-icosphere
  USES_TERMINAL)

if(BONNET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Example data generators (not pipeline stages).
add_executable(bonnet-generate-family examples/generate-family/main.cpp)
target_link_libraries(bonnet-generate-family PRIVATE bonnet_common)
target_precompile_headers(bonnet-generate-family REUSE_FROM bonnet_common)

# `--target stages`: what the pipeline runs, without the tests and benches (the main job's
# build, scripts/run-example.sh).
get_property(bonnet_stage_targets GLOBAL PROPERTY BONNET_STAGES)
add_custom_target(stages DEPENDS ${bonnet_stage_targets} bonnet-generate-family)
