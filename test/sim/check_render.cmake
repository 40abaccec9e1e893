# ctest driver for pfc_render_scene: --help succeeds, a bad option fails, a render writes a
# PNG of plausible size.
execute_process(COMMAND ${RENDER} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "usage: pfc_render_scene")
  message(FATAL_ERROR "--help failed (${rc}): ${out}")
endif()
execute_process(COMMAND ${RENDER} --scene /nonexistent.xml --output x.png RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "does not load")
  message(FATAL_ERROR "a missing scene must fail clearly (${rc}): ${err}")
endif()
file(REMOVE ${OUT})
execute_process(COMMAND ${RENDER} --config ${SCENE} --steps 10 --width 320 --height 240
                        --output ${OUT} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render failed (${rc}): ${err}")
endif()
file(SIZE ${OUT} size)
file(READ ${OUT} magic LIMIT 4 HEX)
if(size LESS 2000 OR NOT magic STREQUAL "89504e47")
  message(FATAL_ERROR "${OUT}: not a plausible PNG (${size} bytes, magic ${magic})")
endif()
message(STATUS "rendered ${OUT}: ${size} bytes")
