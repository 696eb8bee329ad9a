cmake_minimum_required(VERSION 3.22)
project(wrinkle VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Geometry of bump mapping: exact and first-order displaced normals")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(top_level OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(top_level ON)
endif()
option(WRINKLE_BUILD_TESTS "Build the Catch2 test suite" ${top_level})
option(WRINKLE_BUILD_APPS "Build the wrinkle command-line program" ${top_level})
option(WRINKLE_BUILD_BENCH "Build the Google Benchmark programs" ${top_level})
option(WRINKLE_BUILD_EXAMPLES "Build the examples" ${top_level})
option(WRINKLE_BUILD_PYTHON "Build the Python module when pybind11 and python3-dev are found" ${top_level})
option(WRINKLE_WERROR "Treat warnings as errors" OFF)
option(WRINKLE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WRINKLE_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang; implies ASan+UBSan instrumentation)" OFF)
option(WRINKLE_NATIVE "Compile for this machine's CPU (-march=native); off keeps builds portable" OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLEEF REQUIRED IMPORTED_TARGET sleef)
find_package(OpenSubdiv 3.4 REQUIRED)  # cmake/FindOpenSubdiv.cmake: Debian's config file is broken
find_package(OpenMesh REQUIRED)        # no version: Debian ships no version file
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)  # PNG decoding
find_package(ZLIB REQUIRED)            # PNG encoding: deflate in parallel strips
find_package(OpenEXR 3 REQUIRED)
find_package(TinyGLTF REQUIRED)       # Debian's shared libtinygltf: glTF 2.0 import and export
find_package(OpenMP REQUIRED)          # GCC's libgomp: the renderer's tiles

# Flags shared by every target of ours (not exported to users).
add_library(wrinkle_flags INTERFACE)
target_compile_options(wrinkle_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # One rounding per operation everywhere: the runtime-dispatched SIMD clones and the
  # portable code then compute identical arithmetic (no silent FMA contraction).
  -ffp-contract=off
  # sqrt never sets errno, so GCC needs no branch around it and the chunk loops vectorize.
  # Results are unchanged (IEEE sqrt is exact-rounded either way).
  -fno-math-errno
  # No FP trap is ever enabled, so a division or sqrt may run on lanes whose result a select
  # discards: without this, GCC refuses to if-convert `x / (bad ? 1 : J)` for AVX2 and SSE2
  # (AVX-512 masks it), and the chunk loops stay scalar there. Results are unchanged: rounding,
  # NaN and signed-zero rules stay IEEE; only the exception flags are not preserved.
  -fno-trapping-math
  # Our sources reopen the layers' inline namespaces as `namespace wrinkle::core {`, which is
  # standard C++; clang warns about it (and `wrinkle::inline core` upsets clang-format 14).
  $<$<CXX_COMPILER_ID:Clang>:-Wno-inline-namespace-reopened-noninline>
  $<$<BOOL:${WRINKLE_WERROR}>:-Werror>
  $<$<BOOL:${WRINKLE_NATIVE}>:-march=native>)
if(WRINKLE_SANITIZE OR WRINKLE_FUZZ)
  target_compile_options(wrinkle_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(wrinkle_flags INTERFACE -fsanitize=address,undefined)
endif()
if(WRINKLE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WRINKLE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage instrumentation everywhere; the fuzzer's main only in the fuzz targets.
  target_compile_options(wrinkle_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()

if(WRINKLE_BUILD_TESTS)
  enable_testing()  # before any add_subdirectory that registers tests (apps, python, examples)
endif()

add_subdirectory(src)

if(WRINKLE_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(WRINKLE_BUILD_PYTHON)
  # Debian's interpreter has the python3-* packages; another python3 may come first on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "wrinkle: pybind11 or Python development files not found; Python module skipped")
  endif()
endif()
if(WRINKLE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(WRINKLE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(WRINKLE_FUZZ)
  add_subdirectory(fuzz)
endif()
if(WRINKLE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "wrinkle: Google Benchmark not found, bench/ skipped")
  endif()
endif()

# --- install: find_package(wrinkle) for users ------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/wrinkle DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS wrinkle wrinkle_core wrinkle_surface wrinkle_bump wrinkle_texture wrinkle_raster
                wrinkle_scene EXPORT wrinkleTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT wrinkleTargets NAMESPACE wrinkle:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wrinkle)
configure_package_config_file(cmake/wrinkleConfig.cmake.in
  ${PROJECT_BINARY_DIR}/wrinkleConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wrinkle)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wrinkleConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wrinkleConfig.cmake ${PROJECT_BINARY_DIR}/wrinkleConfigVersion.cmake
              cmake/FindOpenSubdiv.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wrinkle)
