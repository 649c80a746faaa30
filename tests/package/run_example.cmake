# Installs thicket into a temporary prefix, builds examples/simplify_for_camera against it with
# find_package(thicket), and runs it on a plant exported by `thicket simplify`: proves the
# installed package works for a program outside the build tree.
# Inputs: BUILD_DIR, SOURCE_DIR, WORK_DIR, THICKET (the executable).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/simplify_for_camera -B ${WORK_DIR}/build
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
file(WRITE ${WORK_DIR}/scene.json [[{
  "camera": {"eye": [3, 2, 8], "look_at": [0, 0.5, 0], "fov": 30},
  "objects": [{"name": "plant", "generator": {"type": "sagebrush", "leaves": 4000, "seed": 3}}]
}]])
run(${THICKET} simplify ${WORK_DIR}/scene.json -o ${WORK_DIR}/frame --no-simplify)
# Far away (1000 units), the 4000-leaf plant must be simplified: fewer elements kept.
run(${WORK_DIR}/build/simplify_for_camera ${WORK_DIR}/frame/plant.ply 1000)
message(STATUS "${last_output}")
# The library finds the same groups in the file as the command line does (thicket classify: its
# materials, split by colour populations; the file's exact sRGB colours and group property).
execute_process(COMMAND ${THICKET} classify ${WORK_DIR}/frame/plant.ply --json
                OUTPUT_VARIABLE report RESULT_VARIABLE code)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "thicket classify failed on the written plant")
endif()
string(JSON groups LENGTH "${report}" aggregate groups)
if(groups LESS 2 OR NOT last_output MATCHES "aggregate: 4000 elements in ${groups} groups")
  message(FATAL_ERROR "the example did not classify the plant as 4000 elements in the ${groups} "
                      "groups thicket classify finds (at least the generator's 2 materials)")
endif()
if(NOT last_output MATCHES "kept ([0-9]+) of 4000 \\(stochastic simplification\\)")
  message(FATAL_ERROR "the example did not simplify the far plant")
endif()
if(NOT CMAKE_MATCH_1 LESS 4000)
  message(FATAL_ERROR "the far plant kept all its leaves")
endif()
