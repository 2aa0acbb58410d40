# anim-tools: libanim (the animation library) and the command-line tools built on it.
cmake_minimum_required(VERSION 3.20)
project(anim-tools VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# compile_commands.json for clang-tidy (make tidy, make tidy-changed).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ANIM_BUILD_TESTS "Build the tests" ON)
option(ANIM_BUILD_BENCHMARKS "Build the benchmarks" ON)
# ASan + UBSan (float-cast-overflow included, every report fatal) on everything built: `make sanitize`.
option(ANIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The libFuzzer targets in fuzz/ (clang only; everything is built with ASan + UBSan): `make fuzz`.
option(ANIM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# The tools' operator new from tools/common/large_allocations.cpp (mmap'd huge-page blocks for large
# buffers; docs/performance.md). OFF gives the C library's allocator. Always off under sanitizers:
# ASan must own operator new to check the heap (a replacement would not even be linked: libasan's
# definition wins), so the allocator is tested on its own by tests/alloc in both kinds of build.
# Warnings are errors (CI: `make test WERROR=ON`); off by default so a newer compiler's new warning
# does not stop a user's build.
option(ANIM_WERROR "Treat compiler warnings as errors" OFF)
option(ANIM_LARGE_ALLOCATIONS "Tools use the large-block allocator for operator new" ON)
# Precompiled headers (clang builds: the checking build): nlohmann/json, glm and the standard headers
# most files include are parsed once per target instead of once per file, and gtest once for all test
# programs. Not with GCC: GCC 12 loses the system-header mark of what a precompiled header holds and
# then reports libstdc++'s own -Wstringop-overflow/-Warray-bounds false positives (an error under
# ANIM_WERROR).
option(ANIM_PCH "Precompile the headers most files include (clang only)" ON)
if(ANIM_PCH AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(ANIM_PCH OFF)
endif()

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(draco REQUIRED)
find_package(CLI11 REQUIRED)
# libanim/render/{png,jpeg}.cpp: preview images and their textures (anim-preview alone links them).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
# libanim/import/assimp_scene.cpp: FBX and Collada (anim-import only; see anim_assimp below).
find_package(assimp REQUIRED)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict inside libstdc++'s std::string operator+ at -O2 (GCC bug 105329), for
  # code that only concatenates strings; no other compiler or version does.
  add_compile_options(-Wno-restrict)
endif()
if(ANIM_WERROR)
  add_compile_options(-Werror)
endif()

set(ANIM_USE_LARGE_ALLOCATIONS ${ANIM_LARGE_ALLOCATIONS})
if(ANIM_SANITIZE OR ANIM_FUZZ)
  if(ANIM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ANIM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # float-cast-overflow is not part of GCC's -fsanitize=undefined; -O1 keeps the suite fast while the
  # stacks stay readable.
  set(ANIM_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # Line tables are all a sanitizer stack needs, and lld links the ~50 instrumented executables
    # several times faster than ld: the checking build is a third of .ci/run (docs/reliability.md).
    add_compile_options(${ANIM_SANITIZER_FLAGS} -O1 -gline-tables-only)
    find_program(ANIM_LLD NAMES ld.lld)
    if(ANIM_LLD)
      add_link_options(-fuse-ld=lld)
    endif()
  else()
    add_compile_options(${ANIM_SANITIZER_FLAGS} -O1 -g)
  endif()
  add_link_options(${ANIM_SANITIZER_FLAGS})
  if(ANIM_FUZZ)
    # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main.
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
  if(ANIM_USE_LARGE_ALLOCATIONS)
    message(STATUS "ANIM_LARGE_ALLOCATIONS is forced OFF under sanitizers (ASan owns operator new)")
    set(ANIM_USE_LARGE_ALLOCATIONS OFF)
  endif()
endif()

# ---- libanim ---------------------------------------------------------------
file(GLOB_RECURSE LIBANIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/libanim/*.cpp)
# The assimp reader is a library of its own (anim_assimp): only anim-import links it, so no other
# tool pays for loading assimp at start-up.
set(ANIM_ASSIMP_SOURCES ${CMAKE_SOURCE_DIR}/libanim/import/assimp_scene.cpp)
list(REMOVE_ITEM LIBANIM_SOURCES ${ANIM_ASSIMP_SOURCES})
file(GLOB_RECURSE LIBANIM_HEADERS CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/libanim/*.h)
# What needs libpng and libjpeg (the preview op, PNG encoding, PNG and JPEG decoding) is a library of
# its own, anim_preview, over anim: only anim-preview, its tests, its benchmark and its fuzz target
# link it, so that no other tool loads libpng or libjpeg.
set(LIBANIM_PREVIEW_SOURCES ${CMAKE_SOURCE_DIR}/libanim/ops/preview.cpp ${CMAKE_SOURCE_DIR}/libanim/render/png.cpp
    ${CMAKE_SOURCE_DIR}/libanim/render/jpeg.cpp ${CMAKE_SOURCE_DIR}/libanim/render/image_decode.cpp)
list(REMOVE_ITEM LIBANIM_SOURCES ${LIBANIM_PREVIEW_SOURCES})
add_library(anim STATIC ${LIBANIM_SOURCES})
add_library(libanim::anim ALIAS anim)
target_include_directories(anim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_compile_definitions(anim PUBLIC ANIM_VERSION="${PROJECT_VERSION}")
# Static Draco and libstdc++ keep start-up to the dynamic loader's minimum: a pipe stage runs often.
target_link_libraries(anim PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE draco::draco_static)
set_target_properties(anim PROPERTIES POSITION_INDEPENDENT_CODE ON OUTPUT_NAME anim)
add_library(anim_preview STATIC ${LIBANIM_PREVIEW_SOURCES})
add_library(libanim::anim_preview ALIAS anim_preview)
target_link_libraries(anim_preview PUBLIC anim PRIVATE PNG::PNG JPEG::JPEG)
set_target_properties(anim_preview PROPERTIES POSITION_INDEPENDENT_CODE ON OUTPUT_NAME anim_preview)
set(ANIM_PCH_HEADERS <algorithm> <cmath> <cstdint> <map> <optional> <string> <vector> <glm/glm.hpp>
    <glm/gtc/quaternion.hpp> <nlohmann/json.hpp>)
if(ANIM_PCH)
  # (anim_preview's four files are compiled without one: its libpng/libjpeg flags may differ.)
  target_precompile_headers(anim PRIVATE ${ANIM_PCH_HEADERS})
endif()
if(ANIM_SANITIZE OR ANIM_FUZZ)
  # An instrumented static library needs the sanitizer runtimes in whatever links it (the installed
  # package's consumers too).
  target_link_options(anim INTERFACE ${ANIM_SANITIZER_FLAGS})
endif()

add_library(anim_assimp STATIC ${ANIM_ASSIMP_SOURCES})
target_link_libraries(anim_assimp PUBLIC anim PRIVATE assimp::assimp)

# ---- tools -----------------------------------------------------------------
file(GLOB TOOLS_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/common/*.cpp)
list(REMOVE_ITEM TOOLS_COMMON_SOURCES ${CMAKE_SOURCE_DIR}/tools/common/large_allocations.cpp
     ${CMAKE_SOURCE_DIR}/tools/common/large_allocations_new.cpp)
add_library(anim_tools_common STATIC ${TOOLS_COMMON_SOURCES})
target_link_libraries(anim_tools_common PUBLIC anim CLI11::CLI11)
# The allocator as a unit (tests/alloc calls it directly) and, as objects linked into every tool so
# that the replacement cannot be dropped silently, the operator new built on it.
add_library(anim_large_blocks STATIC ${CMAKE_SOURCE_DIR}/tools/common/large_allocations.cpp)
target_include_directories(anim_large_blocks PUBLIC ${CMAKE_SOURCE_DIR})
if(ANIM_USE_LARGE_ALLOCATIONS)
  add_library(anim_large_allocations OBJECT ${CMAKE_SOURCE_DIR}/tools/common/large_allocations_new.cpp)
  target_link_libraries(anim_large_allocations PUBLIC anim_large_blocks)
endif()

set(ANIM_TOOLS)
file(GLOB TOOL_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/*)
foreach(dir ${TOOL_DIRS})
  get_filename_component(tool ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND NOT tool STREQUAL "common" AND EXISTS ${dir}/main.cpp)
    add_executable(${tool} ${dir}/main.cpp)
    target_link_libraries(${tool} PRIVATE anim_tools_common)
    if(tool STREQUAL "anim-preview")
      target_link_libraries(${tool} PRIVATE anim_preview)
    endif()
    if(ANIM_USE_LARGE_ALLOCATIONS)
      target_link_libraries(${tool} PRIVATE anim_large_allocations)
    endif()
    # anim-import loads libassimp.so, which brings the shared libstdc++ anyway: one C++ runtime in the
    # process, so that an exception or a type crossing into assimp is the same type on both sides.
    if(NOT (ANIM_SANITIZE OR ANIM_FUZZ) AND NOT tool STREQUAL "anim-import")
      # (Sanitizer runtimes are shared libraries that interpose on the C++ runtime: keep it shared.)
      target_link_options(${tool} PRIVATE -static-libstdc++ -static-libgcc)
    endif()
    if(tool STREQUAL "anim-import")
      target_link_libraries(${tool} PRIVATE anim_assimp)
    endif()
    set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    list(APPEND ANIM_TOOLS ${tool})
  endif()
endforeach()

# The ops of libanim/ops (one header per op; common.h is what they share): the fuzz targets and the
# tests' generated lists (tests/CMakeLists.txt) take them from here.
file(GLOB ANIM_OP_HEADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/libanim/ops/*.h)
set(ANIM_OPS)
foreach(header ${ANIM_OP_HEADERS})
  get_filename_component(op ${header} NAME_WE)
  if(NOT op STREQUAL "common")
    list(APPEND ANIM_OPS ${op})
  endif()
endforeach()

# ---- samples ---------------------------------------------------------------
if(EXISTS ${CMAKE_SOURCE_DIR}/samples/make_sample_rig.cpp)
add_executable(make-sample-rig ${CMAKE_SOURCE_DIR}/samples/make_sample_rig.cpp)
target_link_libraries(make-sample-rig PRIVATE anim)
set_target_properties(make-sample-rig PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/samples/make_sample_scene.cpp)
# samples/vehicle.gltf: a scene with a texture (encoded through anim_preview's PNG writer).
add_executable(make-sample-scene ${CMAKE_SOURCE_DIR}/samples/make_sample_scene.cpp)
target_link_libraries(make-sample-scene PRIVATE anim_preview)
set_target_properties(make-sample-scene PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# What `make demo` builds: libanim, the tools and the sample generator, none of the tests.
add_custom_target(programs)
add_dependencies(programs ${ANIM_TOOLS})
if(TARGET make-sample-rig)
  add_dependencies(programs make-sample-rig)
endif()
if(TARGET make-sample-scene)
  add_dependencies(programs make-sample-scene)
endif()

# ---- tests and benchmarks --------------------------------------------------
if(ANIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(TARGET alloc_tests)
    target_link_libraries(alloc_tests PRIVATE anim_large_blocks)
  endif()
endif()
if(ANIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(ANIM_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install ---------------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS anim anim_preview EXPORT libanimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ${ANIM_TOOLS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(header ${LIBANIM_HEADERS})
  get_filename_component(header_dir ${header} DIRECTORY)
  install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${header_dir})
endforeach()
install(EXPORT libanimTargets NAMESPACE libanim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libanim)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/libanimConfig.cmake.in
  ${CMAKE_BINARY_DIR}/libanimConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libanim)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/libanimConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/libanimConfig.cmake ${CMAKE_BINARY_DIR}/libanimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libanim)
