# thicket::hybrid, the library users link: file formats (io/), assets (assets/) and the frame
# (frame/); and the thicket executable (cli/), which also links the benchmark suites (bench/).
find_package(tinyobjloader CONFIG REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/assets/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/frame/*.cpp)
add_library(thicket_hybrid ${sources})
add_library(thicket::hybrid ALIAS thicket_hybrid)
target_include_directories(thicket_hybrid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(thicket_hybrid
  PUBLIC thicket::files thicket::stochastic thicket::meshlod thicket::render nlohmann_json::nlohmann_json
  PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF Eigen3::Eigen CGAL::CGAL PkgConfig::OIIO TBB::tbb thicket_warnings)

# The benchmark suites and the demo: their own target, not part of the installed library.
add_subdirectory(${PROJECT_SOURCE_DIR}/bench ${PROJECT_BINARY_DIR}/bench)

# The version and commit, rewritten by every build only when they change (cmake/version.cmake).
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(thicket_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${generated}/thicket_version.h -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${generated}/thicket_version.h VERBATIM)

# thicket-engine does the work: every subcommand (cli/).
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(thicket-engine ${cli_sources})
add_dependencies(thicket-engine thicket_version)
target_include_directories(thicket-engine PRIVATE ${generated})
target_link_libraries(thicket-engine PRIVATE thicket::hybrid thicket_bench CLI11::CLI11
                      PkgConfig::OIIO thicket_warnings)

# thicket-simplify: `thicket simplify` for meshes without OpenImageIO's libraries, handing
# scenes, textures and usage errors to thicket-engine (lean/main.cpp). --as-needed drops the
# shared libraries none of its code calls; tests/hybrid/cli/simplify_engine_test.cpp checks that
# OpenImageIO is not among them.
add_executable(thicket-simplify lean/main.cpp lean/deferred.cpp lean/hand_over.cpp
               cli/simplify_command.cpp cli/cli_conventions.cpp)
target_link_libraries(thicket-simplify PRIVATE thicket::hybrid CLI11::CLI11 thicket_warnings)
target_link_options(thicket-simplify PRIVATE -Wl,--as-needed)

# thicket-render: `thicket render --tile` / `--region` (the tasks of a split frame) without
# OpenImageIO's libraries, handing whole frames, textured scenes and usage errors to
# thicket-engine (lean/render_main.cpp); tests/hybrid/cli/render_engine_test.cpp checks that
# OpenImageIO is not among them.
add_executable(thicket-render lean/render_main.cpp lean/render_deferred.cpp lean/exr_part.cpp
               lean/hand_over.cpp cli/render_command.cpp cli/cli_conventions.cpp
               cli/frame_tiles.cpp cli/prepare_command.cpp)
add_dependencies(thicket-render thicket_version)
target_include_directories(thicket-render PRIVATE ${generated})
# The part is written with OpenEXR's own library (a few libraries, not OpenImageIO's plugins).
find_package(OpenEXR 3 CONFIG REQUIRED)
target_link_libraries(thicket-render PRIVATE thicket::hybrid CLI11::CLI11 OpenEXR::OpenEXR
                      thicket_warnings)
target_link_options(thicket-render PRIVATE -Wl,--as-needed)

# thicket is what users run: a launcher that links none of the engine's libraries, answers
# --help and --version at once and executes the engine for everything else (launcher/). Its
# top-level help is the engine's own, captured when the engine is built.
add_custom_command(OUTPUT ${generated}/thicket_help.inc
  COMMAND ${CMAKE_COMMAND} -DENGINE=$<TARGET_FILE:thicket-engine>
          -DOUT=${generated}/thicket_help.inc -P ${PROJECT_SOURCE_DIR}/cmake/embed_help.cmake
  DEPENDS thicket-engine ${PROJECT_SOURCE_DIR}/cmake/embed_help.cmake VERBATIM)
add_executable(thicket launcher/launcher.cpp ${generated}/thicket_help.inc)
add_dependencies(thicket thicket_version thicket-simplify thicket-render)  # executes them
target_include_directories(thicket PRIVATE ${generated} ${PROJECT_SOURCE_DIR})
include(GNUInstallDirs)
target_compile_definitions(thicket PRIVATE THICKET_LIBEXEC_DIR="${CMAKE_INSTALL_LIBEXECDIR}")
target_link_libraries(thicket PRIVATE thicket_warnings)
