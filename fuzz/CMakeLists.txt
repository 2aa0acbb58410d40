# libFuzzer targets (ANIM_FUZZ=ON, clang): the reader, the URI helpers, the JSON text fast path, the
# writer, the BVH reader (fuzz-bvh) and one target per op (fuzz-op-import reads BVH bytes); `make fuzz` builds and runs them (fuzz/run.sh), `make fuzz-smoke` runs
# a few thousand inputs each.
# One target per op of libanim/ops (ANIM_OPS, from its headers): a new op without a case in fuzz_op.cpp
# stops the fuzz build at its #error, and tests/structure checks every op has a case.
set(ANIM_FUZZ_OPS ${ANIM_OPS})
set(ANIM_FUZZ_TARGETS)

# The structure-aware mutator, compiled once for the document targets.
add_library(anim_fuzz_mutator OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/mutator.cpp)
target_link_libraries(anim_fuzz_mutator PRIVATE anim)

function(anim_fuzz_target name source)
  add_executable(${name} ${source} ${ARGN})
  target_link_libraries(${name} PRIVATE anim)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  set(ANIM_FUZZ_TARGETS ${ANIM_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

anim_fuzz_target(fuzz-document ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_document.cpp $<TARGET_OBJECTS:anim_fuzz_mutator>)
anim_fuzz_target(fuzz-write ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_write.cpp $<TARGET_OBJECTS:anim_fuzz_mutator>)
anim_fuzz_target(fuzz-uri ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_uri.cpp)
anim_fuzz_target(fuzz-json-text ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_json_text.cpp)
anim_fuzz_target(fuzz-bvh ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_bvh.cpp)
foreach(op ${ANIM_FUZZ_OPS})
  string(REPLACE "_" "-" dashed ${op})
  anim_fuzz_target(fuzz-op-${dashed} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_op.cpp $<TARGET_OBJECTS:anim_fuzz_mutator>)
  target_compile_definitions(fuzz-op-${dashed} PRIVATE ANIM_FUZZ_OP_${op})
  if(op STREQUAL "preview")
    target_link_libraries(fuzz-op-${dashed} PRIVATE anim_preview)
  endif()
endforeach()

add_custom_target(fuzz-targets DEPENDS ${ANIM_FUZZ_TARGETS})
