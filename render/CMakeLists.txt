# thicket::render: the Embree ray tracer, cameras, shading, image I/O and comparison (OpenImageIO).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(thicket_render ${sources})
add_library(thicket::render ALIAS thicket_render)
target_include_directories(thicket_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(thicket_render PUBLIC TBB::tbb PRIVATE thicket::files embree PkgConfig::OIIO thicket_warnings)
