find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest binary per module: every tests/<module>/*_test.cpp goes into
# thicket_<module>_tests, linked against that module only (hybrid sees all).
foreach(module IN LISTS THICKET_MODULES)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(sources)
    add_executable(thicket_${module}_tests ${sources})
    target_link_libraries(thicket_${module}_tests PRIVATE thicket::${module} GTest::gtest_main
                          thicket_warnings)
    target_compile_definitions(thicket_${module}_tests PRIVATE
                               THICKET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(module STREQUAL "hybrid")
      # The CLI tests run the real executable.
      target_compile_definitions(thicket_hybrid_tests PRIVATE
                                 THICKET_EXECUTABLE="$<TARGET_FILE:thicket>")
      add_dependencies(thicket_hybrid_tests thicket)
    endif()
    gtest_discover_tests(thicket_${module}_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${module})
  endif()
endforeach()
