# thicket::hybrid, the library users link: file formats (io/), assets (assets/) and the frame
# (frame/); and the thicket executable (cli/), which also links the benchmark suites (bench/).
find_package(tinyobjloader CONFIG REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/assets/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/frame/*.cpp)
add_library(thicket_hybrid ${sources})
add_library(thicket::hybrid ALIAS thicket_hybrid)
target_include_directories(thicket_hybrid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(thicket_hybrid
  PUBLIC thicket::stochastic thicket::meshlod thicket::render nlohmann_json::nlohmann_json
  PRIVATE tinyobjloader::tinyobjloader CGAL::CGAL PkgConfig::OIIO TBB::tbb thicket_warnings)

# The benchmark suites and the demo: their own target, not part of the installed library.
add_subdirectory(${PROJECT_SOURCE_DIR}/bench ${PROJECT_BINARY_DIR}/bench)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(thicket ${cli_sources})
target_link_libraries(thicket PRIVATE thicket::hybrid thicket_bench CLI11::CLI11 thicket_warnings)
