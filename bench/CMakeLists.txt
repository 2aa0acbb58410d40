# Google Benchmark kernels: one executable per bench/*_bench.cpp. Run them with `make bench`.
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE anim benchmark::benchmark benchmark::benchmark_main)
  if(name STREQUAL "preview_bench")
    target_link_libraries(${name} PRIVATE anim_preview)
  endif()
  target_compile_definitions(${name} PRIVATE ANIM_ASSETS_DIR="${CMAKE_SOURCE_DIR}/../shared/assets")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# Whole-process baselines and inputs for bench/tools.sh (not Google Benchmark kernels).
find_package(TinyGLTF QUIET)
if(TinyGLTF_FOUND)
  add_executable(tinygltf-roundtrip ${CMAKE_CURRENT_SOURCE_DIR}/tinygltf_roundtrip.cpp)
  target_link_libraries(tinygltf-roundtrip PRIVATE TinyGLTF::TinyGLTF)
  set_target_properties(tinygltf-roundtrip PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()
add_executable(make-large-skinned ${CMAKE_CURRENT_SOURCE_DIR}/make_large_skinned.cpp)
target_link_libraries(make-large-skinned PRIVATE anim)
set_target_properties(make-large-skinned PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# make-long-bvh: the generated take anim-import is timed on (bench/import.sh).
add_executable(make-long-bvh ${CMAKE_CURRENT_SOURCE_DIR}/make_long_bvh.cpp)
target_link_libraries(make-long-bvh PRIVATE anim)
set_target_properties(make-long-bvh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# anim-error: world-space error of one file's animations against another's (bench/compress_peers.sh).
add_executable(anim-error ${CMAKE_CURRENT_SOURCE_DIR}/anim_error.cpp)
target_link_libraries(anim-error PRIVATE anim_tools_common)
target_include_directories(anim-error PRIVATE ${CMAKE_SOURCE_DIR})
set_target_properties(anim-error PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
