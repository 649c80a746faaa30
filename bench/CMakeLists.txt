# thicket_bench: the `thicket bench` suites, their runner and plots, and the `thicket demo`
# scene. Linked by the thicket executable and the tests; not installed with thicket::hybrid.
file(GLOB_RECURSE bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(thicket_bench STATIC ${bench_sources})
target_include_directories(thicket_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(thicket_bench PUBLIC thicket::hybrid
                      PRIVATE PkgConfig::OIIO TBB::tbb thicket_warnings)
