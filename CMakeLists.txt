cmake_minimum_required(VERSION 3.20)
project(thicket VERSION 0.1.0 LANGUAGES CXX)

# Release by default: thicket is a renderer, and debug builds are 10x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(THICKET_WERROR "Treat warnings as errors" ON)
option(THICKET_BUILD_TESTS "Build the unit and comparison tests" ON)
option(THICKET_BUILD_BENCHMARKS "Build the benchmarks (tests/<module>/*_bench.cpp)" ON)

# Warnings apply to thicket's own code only; third-party headers come in through
# imported targets, which CMake includes as SYSTEM.
add_library(thicket_warnings INTERFACE)
target_compile_options(thicket_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
                       $<$<BOOL:${THICKET_WERROR}>:-Werror>)

# Reliability builds (scripts/test-sanitizers): AddressSanitizer and UndefinedBehaviorSanitizer
# on everything, and libFuzzer targets (clang only) for every input parser.
option(THICKET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(THICKET_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(THICKET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(THICKET_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "THICKET_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
# OpenMesh before CGAL: CGAL puts its own FindOpenMesh.cmake on the module path.
find_package(OpenMesh CONFIG REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)
find_package(embree 3 REQUIRED)
# OpenImageIO's CMake config is broken on Debian 12 (it lists a missing opencv4 path).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# glTF: Debian ships tinygltf as a shared library (its implementation compiled there, with
# Debian's stb_image and nlohmann-json), so no thicket file defines TINYGLTF_IMPLEMENTATION.
find_package(TinyGLTF CONFIG REQUIRED)
# meshoptimizer: a comparison anchor in the meshlod benchmarks only.
find_package(meshoptimizer CONFIG REQUIRED)

# THICKET_MODULES lets one module be built and tested alone (hybrid needs all).
set(THICKET_MODULES "stochastic;meshlod;render;hybrid" CACHE STRING "Modules to build")
add_subdirectory(files)  # what every module writes files with
foreach(module IN LISTS THICKET_MODULES)
  add_subdirectory(${module})
endforeach()

if(THICKET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(THICKET_FUZZ)
  # libFuzzer's coverage instrumentation goes where the fuzzers' inputs go: the scene and mesh
  # parsers and the frame (hybrid), the element file reader (stochastic) and decimation
  # (meshlod, for fuzz_decimate). render is left out: no fuzzer's input decides its control
  # flow beyond what the scene already does, and there the instrumentation (a callback on every
  # comparison) would only slow the sanitized unit tests.
  foreach(library thicket_hybrid thicket_stochastic thicket_meshlod)
    if(TARGET ${library})
      target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
  endforeach()
  add_subdirectory(tests/fuzz)
endif()

# Installation: headers under include/thicket/<module>/, the four libraries and the executable,
# and a CMake package so that find_package(thicket) works (see examples/simplify_for_camera).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(THICKET_LIBRARIES thicket_files thicket_stochastic thicket_meshlod thicket_render thicket_hybrid)
foreach(library IN LISTS THICKET_LIBRARIES)
  if(TARGET ${library})
    string(REPLACE "thicket_" "" name ${library})
    # The modules declare the source tree as their include root; installed, it is include/thicket.
    set_target_properties(${library} PROPERTIES EXPORT_NAME ${name}
      INTERFACE_INCLUDE_DIRECTORIES
      "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>;$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/thicket>")
    install(DIRECTORY ${name} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/thicket
            FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE PATTERN "detail" EXCLUDE)
  endif()
endforeach()
if(TARGET thicket_hybrid)
  install(TARGETS ${THICKET_LIBRARIES} thicket_warnings EXPORT thicketTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS thicket RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS thicket-engine thicket-simplify thicket-render RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/thicket)
  install(EXPORT thicketTargets NAMESPACE thicket::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/thicket)
  configure_package_config_file(cmake/thicketConfig.cmake.in
    ${PROJECT_BINARY_DIR}/thicketConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/thicket)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/thicketConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/thicketConfig.cmake
          ${PROJECT_BINARY_DIR}/thicketConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/thicket)
endif()
