# thicket::meshlod: decimation of connected meshes (OpenMesh), error measurement (CGAL).
# CGAL's headers are heavy: keep them in as few translation units as possible.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(thicket_meshlod ${sources})
add_library(thicket::meshlod ALIAS thicket_meshlod)
target_include_directories(thicket_meshlod PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(thicket_meshlod PRIVATE thicket::files OpenMeshCore OpenMeshTools CGAL::CGAL
                      CGAL::Eigen3_support TBB::tbb thicket_warnings)
# OpenMesh's VectorT leaves its elements uninitialised by design; once PropertyT<Vec3d>::push_back
# is inlined into decimate.cpp, collapse_engine.cpp or repair.cpp, GCC 12's -Wmaybe-uninitialized
# fires on it even though the header is SYSTEM (middle-end warnings follow the inlined code).
# Silenced for those files only.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/decimate.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/collapse_engine.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/repair.cpp PROPERTIES
                            COMPILE_OPTIONS -Wno-maybe-uninitialized)
