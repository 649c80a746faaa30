# thicket::stochastic: the paper (Cook et al. 2007). Standard library only.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(thicket_stochastic ${sources})
add_library(thicket::stochastic ALIAS thicket_stochastic)
target_include_directories(thicket_stochastic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(thicket_stochastic PRIVATE thicket::files thicket_warnings)
