# libFuzzer targets: one per input parser, the scene-to-render path and decimation. scripts/test-sanitizers builds and runs each for a
# bounded time on its seed corpus (tests/fuzz/corpus/<name>/); README.md documents longer runs.
function(thicket_fuzzer name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE thicket::hybrid)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE ${ARGN})
endfunction()
thicket_fuzzer(scene scene_fuzzer.cpp)
thicket_fuzzer(obj mesh_fuzzer.cpp THICKET_FUZZ_EXTENSION=".obj")
thicket_fuzzer(off mesh_fuzzer.cpp THICKET_FUZZ_EXTENSION=".off")
thicket_fuzzer(ply mesh_fuzzer.cpp THICKET_FUZZ_EXTENSION=".ply")
thicket_fuzzer(stl mesh_fuzzer.cpp THICKET_FUZZ_EXTENSION=".stl")
thicket_fuzzer(gltf mesh_fuzzer.cpp THICKET_FUZZ_EXTENSION=".gltf")  # JSON, buffers as data URIs
thicket_fuzzer(glb mesh_fuzzer.cpp THICKET_FUZZ_EXTENSION=".glb")
thicket_fuzzer(elements element_fuzzer.cpp)
thicket_fuzzer(hair hair_fuzzer.cpp)
thicket_fuzzer(render render_fuzzer.cpp)      # scene -> prepare -> plan -> simplify -> render
thicket_fuzzer(decimate decimate_fuzzer.cpp)  # arbitrary polygons through meshlod::simplify
