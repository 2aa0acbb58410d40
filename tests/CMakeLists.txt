# Tests: one GoogleTest executable per module folder (tests/<module>/*_test.cpp), run through CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

# The lists the tests take from the build, so that a new tools/<tool>/ folder or libanim/ops/<op>.h is
# covered without editing a test: generated/build_lists.h (kBuiltTools, kLibanimOps) and, for
# tests/golden/outputs.sh, bin/anim-tools.list (one tool a line).
set(ANIM_TOOLS_QUOTED)
foreach(tool ${ANIM_TOOLS})
  string(APPEND ANIM_TOOLS_QUOTED "\"${tool}\", ")
endforeach()
set(ANIM_OPS_QUOTED)
foreach(op ${ANIM_OPS})
  string(APPEND ANIM_OPS_QUOTED "\"${op}\", ")
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/support/build_lists.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_lists.h
               @ONLY)
string(REPLACE ";" "\n" ANIM_TOOLS_LINES "${ANIM_TOOLS}")
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/bin/anim-tools.list CONTENT "${ANIM_TOOLS_LINES}\n")

file(GLOB TEST_MODULES LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TEST_MODULES})
  get_filename_component(module ${dir} NAME)
  file(GLOB module_tests CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  if(IS_DIRECTORY ${dir} AND module_tests)
    add_executable(${module}_tests ${module_tests})
    target_include_directories(${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
    target_link_libraries(${module}_tests PRIVATE anim GTest::gtest GTest::gtest_main)
    target_compile_definitions(${module}_tests PRIVATE
      ANIM_ASSETS_DIR="${CMAKE_SOURCE_DIR}/../shared/assets"
      ANIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      ANIM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    # The preview op and its codecs (render) are a library of their own.
    if(module STREQUAL "render")
      target_link_libraries(${module}_tests PRIVATE anim_preview JPEG::JPEG)
    endif()
    # Tests that run the programs need them built first.
    if(module STREQUAL "samples")
      add_dependencies(${module}_tests make-sample-rig make-sample-scene)
    elseif(module STREQUAL "fbx")
      # FBX and Collada fixtures are written at test time by assimp's exporter; anim-import reads them.
      target_link_libraries(${module}_tests PRIVATE assimp::assimp)
      add_dependencies(${module}_tests anim-import)
    elseif(module STREQUAL "cli")
      add_dependencies(${module}_tests ${ANIM_TOOLS} make-sample-rig)
      target_link_libraries(${module}_tests PRIVATE anim_preview)
    elseif(module STREQUAL "tools_common")
      # Units of tools/common (the command-line contract) are tested against that library itself.
      target_link_libraries(${module}_tests PRIVATE anim_tools_common)
    endif()
    gtest_discover_tests(${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
    if(ANIM_PCH)
      # One precompiled header for every test program built alike; tools_common and alloc link
      # libraries of their own (other flags), so they precompile their own.
      if(module MATCHES "^(tools_common|alloc)$")
        target_precompile_headers(${module}_tests PRIVATE ${ANIM_PCH_HEADERS} <gtest/gtest.h>)
      elseif(NOT ANIM_TEST_PCH_OWNER)
        target_precompile_headers(${module}_tests PRIVATE ${ANIM_PCH_HEADERS} <gtest/gtest.h>)
        set(ANIM_TEST_PCH_OWNER ${module}_tests)
      else()
        target_precompile_headers(${module}_tests REUSE_FROM ${ANIM_TEST_PCH_OWNER})
      endif()
    endif()
  endif()
endforeach()

# `make install` gives a usable package: headers, static library and find_package(libanim).
add_test(NAME install.find_package
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(install.find_package PROPERTIES LABELS install)
