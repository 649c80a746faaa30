# thicket::hybrid: scene, import, classification, planner, pipeline; and the thicket executable.
find_package(tinyobjloader CONFIG REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(thicket_hybrid ${sources})
add_library(thicket::hybrid ALIAS thicket_hybrid)
target_include_directories(thicket_hybrid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(thicket_hybrid
  PUBLIC thicket::stochastic thicket::meshlod thicket::render nlohmann_json::nlohmann_json
  PRIVATE tinyobjloader::tinyobjloader CGAL::CGAL PkgConfig::OIIO TBB::tbb thicket_warnings)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(thicket main.cpp ${cli_sources})
target_link_libraries(thicket PRIVATE thicket::hybrid CLI11::CLI11 thicket_warnings)
