# The robot visits the posts in order: `run` says it succeeded, and at each TOUCH decision the
# recording's true pose is at the right post (`why`). The recording replays bit for bit.

# A non-negative number of metres ("1.234", "0.5", "2") as whole millimetres (CMake's math() has
# integers only; the room lies in positive coordinates).
function(to_mm metres out)
  if(NOT metres MATCHES "^([0-9]+)(\\.([0-9]*))?$")
    message(FATAL_ERROR "expected a non-negative number of metres, got '${metres}'")
  endif()
  set(frac "${CMAKE_MATCH_3}000")
  string(SUBSTRING "${frac}" 0 3 frac)
  math(EXPR mm "${CMAKE_MATCH_1} * 1000 + 1${frac} - 1000")
  set(${out} ${mm} PARENT_SCOPE)
endfunction()

set(posts_x 1900 1800 500)  # posts.sim, mm
set(posts_y 600 1900 1800)
foreach(seed 1 2 3)
  set(record ${WORK}/visit-${seed}.mcap)
  execute_process(COMMAND ${MBL} run ${SOURCE}/posts.sim --module visit_posts --rules ${SOURCE}/posts.mbt
                          --seed ${seed} --json --record ${record}
                  OUTPUT_VARIABLE run RESULT_VARIABLE code)
  string(JSON status GET "${run}" status)
  if(NOT code EQUAL 0 OR NOT status STREQUAL "succeeded")
    message(FATAL_ERROR "seed ${seed}: the module did not succeed (exit ${code}): ${run}")
  endif()
  execute_process(COMMAND ${MBL} why ${record} --rule TOUCH --json OUTPUT_VARIABLE why RESULT_VARIABLE code)
  string(JSON touches LENGTH "${why}" spans)
  if(NOT code EQUAL 0 OR NOT touches EQUAL 3)
    message(FATAL_ERROR "seed ${seed}: expected 3 TOUCH decisions, got ${touches}: ${why}")
  endif()
  foreach(k 0 1 2)
    string(JSON frame GET "${why}" spans ${k} first_frame)
    execute_process(COMMAND ${MBL} why ${record} --frame ${frame} --json OUTPUT_VARIABLE tick)
    string(JSON x GET "${tick}" true_pose 0)
    string(JSON y GET "${tick}" true_pose 1)
    to_mm(${x} x_mm)
    to_mm(${y} y_mm)
    list(GET posts_x ${k} px)
    list(GET posts_y ${k} py)
    math(EXPR d2 "(${x_mm} - ${px}) * (${x_mm} - ${px}) + (${y_mm} - ${py}) * (${y_mm} - ${py})")
    # Centre to centre: robot radius 93 mm + post radius 30 mm + CLOSE's 100 mm, and slack.
    if(d2 GREATER 62500)
      message(FATAL_ERROR "seed ${seed}: TOUCH ${k} at (${x}, ${y}) m, not at post ${k} (${px}, ${py}) mm")
    endif()
  endforeach()
  execute_process(COMMAND ${MBL} replay ${record} --verify OUTPUT_VARIABLE replay RESULT_VARIABLE code)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "seed ${seed}: replay --verify failed: ${replay}")
  endif()
  message(STATUS "seed ${seed}: visited the three posts in order; replayed bit for bit")
endforeach()
