find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# One GoogleTest binary per module: every tests/<module>/**/*_test.cpp (the folders mirror the
# module's) goes into thicket_<module>_tests, linked against that module only (hybrid sees all,
# and the benchmark suites, whose demo scene its tests share).
foreach(module IN LISTS THICKET_MODULES)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  # Tests against a real cluster (*_cluster_test.cpp) are their own binary and label, below.
  list(FILTER sources EXCLUDE REGEX "_cluster_test\\.cpp$")
  if(sources)
    add_executable(thicket_${module}_tests ${sources})
    target_link_libraries(thicket_${module}_tests PRIVATE thicket::${module} GTest::gtest_main
                          thicket_warnings)
    target_compile_definitions(thicket_${module}_tests PRIVATE
                               THICKET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(module STREQUAL "hybrid")
      # The CLI tests run the real executable.
      # glTF-Validator goes into the build tree (scripts/gltf-validate installs it there).
      target_compile_definitions(thicket_hybrid_tests PRIVATE
                                 THICKET_EXECUTABLE="$<TARGET_FILE:thicket>"
                                 THICKET_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
      add_dependencies(thicket_hybrid_tests thicket)
      target_link_libraries(thicket_hybrid_tests PRIVATE thicket_bench)
    endif()
    # Tests keep their progressive-mesh caches in the build tree, not in the user's cache.
    gtest_discover_tests(thicket_${module}_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${module}
                         ENVIRONMENT THICKET_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache)
  endif()
endforeach()

# The texture tests write their images with OpenImageIO (the libraries link it privately).
foreach(module render hybrid)
  if(TARGET thicket_${module}_tests)
    target_link_libraries(thicket_${module}_tests PRIVATE PkgConfig::OIIO)
  endif()
endforeach()

# thicket slurm --submit against a real one-node Slurm cluster (scripts/slurm-cluster installs
# and starts it): label slurm, so `ctest -L slurm` runs it alone and `ctest -LE slurm` skips it.
add_executable(thicket_slurm_cluster_tests
               ${CMAKE_CURRENT_SOURCE_DIR}/hybrid/cli/slurm_cluster_test.cpp)
target_link_libraries(thicket_slurm_cluster_tests PRIVATE GTest::gtest_main thicket_warnings)
target_compile_definitions(thicket_slurm_cluster_tests PRIVATE
                           THICKET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           THICKET_EXECUTABLE="$<TARGET_FILE:thicket>")
add_dependencies(thicket_slurm_cluster_tests thicket)
gtest_discover_tests(thicket_slurm_cluster_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS slurm TIMEOUT 300
                     ENVIRONMENT THICKET_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache)

# The benchmark suites' own tests (tests/bench/, mirroring bench/).
if(TARGET thicket_bench)
  file(GLOB_RECURSE bench_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_test.cpp)
  add_executable(thicket_bench_tests ${bench_test_sources})
  target_link_libraries(thicket_bench_tests PRIVATE thicket_bench GTest::gtest_main thicket_warnings)
  target_compile_definitions(thicket_bench_tests PRIVATE THICKET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(thicket_bench_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bench
                       ENVIRONMENT THICKET_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache)
endif()

# Benchmarks (Google Benchmark), not tests: every tests/<module>/*_bench.cpp goes into
# thicket_<module>_bench. They are built with the tests but never run by CTest; results and the
# commands that regenerate them are recorded in bench/README.md.
foreach(module IN LISTS THICKET_MODULES)
  if(NOT THICKET_BUILD_BENCHMARKS)
    break()
  endif()
  file(GLOB_RECURSE bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_bench.cpp)
  if(bench_sources)
    add_executable(thicket_${module}_bench ${bench_sources})
    target_link_libraries(thicket_${module}_bench PRIVATE thicket::${module} benchmark::benchmark
                          thicket_warnings)
    target_compile_definitions(thicket_${module}_bench PRIVATE
                               THICKET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()

if(TARGET thicket_hybrid_bench)
  target_link_libraries(thicket_hybrid_bench PRIVATE thicket_bench)
endif()

# meshlod's benchmarks compare against CGAL, meshoptimizer and OpenMesh's stock decimater
# (tests/meshlod/anchors_bench.cpp); OpenMesh's VectorT trips GCC 12's -Wmaybe-uninitialized once
# inlined (see meshlod/CMakeLists.txt).
if(TARGET thicket_meshlod_bench)
  target_link_libraries(thicket_meshlod_bench PRIVATE meshoptimizer::meshoptimizer CGAL::CGAL
                        CGAL::Eigen3_support OpenMeshCore OpenMeshTools)
  target_compile_options(thicket_meshlod_bench PRIVATE -Wno-maybe-uninitialized)
endif()

# The installed CMake package, used by a program outside the build tree.
if(TARGET thicket)
  add_test(NAME package.example_builds_against_installed_thicket
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package
                   -DTHICKET=$<TARGET_FILE:thicket> -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_example.cmake)
  set_tests_properties(package.example_builds_against_installed_thicket PROPERTIES LABELS package)
endif()

# The render benchmark compares the renderer with a bare Embree loop (tests/render/render_bench.cpp).
if(TARGET thicket_render_bench)
  target_link_libraries(thicket_render_bench PRIVATE embree)
endif()
