# anim-tools: libanim (the animation library) and the command-line tools built on it.
cmake_minimum_required(VERSION 3.20)
project(anim-tools VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ANIM_BUILD_TESTS "Build the tests" ON)
option(ANIM_BUILD_BENCHMARKS "Build the benchmarks" ON)

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(draco REQUIRED)
find_package(CLI11 REQUIRED)

add_compile_options(-Wall -Wextra)

# ---- libanim ---------------------------------------------------------------
file(GLOB_RECURSE LIBANIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/libanim/*.cpp)
file(GLOB_RECURSE LIBANIM_HEADERS CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/libanim/*.h)
add_library(anim STATIC ${LIBANIM_SOURCES})
add_library(libanim::anim ALIAS anim)
target_include_directories(anim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_compile_definitions(anim PUBLIC ANIM_VERSION="${PROJECT_VERSION}")
# Static Draco and libstdc++ keep start-up to the dynamic loader's minimum: a pipe stage runs often.
target_link_libraries(anim PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE draco::draco_static)
set_target_properties(anim PROPERTIES POSITION_INDEPENDENT_CODE ON OUTPUT_NAME anim)

# ---- tools -----------------------------------------------------------------
file(GLOB TOOLS_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/common/*.cpp)
add_library(anim_tools_common STATIC ${TOOLS_COMMON_SOURCES})
target_link_libraries(anim_tools_common PUBLIC anim CLI11::CLI11)

set(ANIM_TOOLS)
file(GLOB TOOL_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/*)
foreach(dir ${TOOL_DIRS})
  get_filename_component(tool ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND NOT tool STREQUAL "common" AND EXISTS ${dir}/main.cpp)
    add_executable(${tool} ${dir}/main.cpp)
    target_link_libraries(${tool} PRIVATE anim_tools_common)
    target_link_options(${tool} PRIVATE -static-libstdc++ -static-libgcc)
    set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    list(APPEND ANIM_TOOLS ${tool})
  endif()
endforeach()

# ---- samples ---------------------------------------------------------------
if(EXISTS ${CMAKE_SOURCE_DIR}/samples/make_sample_rig.cpp)
add_executable(make-sample-rig ${CMAKE_SOURCE_DIR}/samples/make_sample_rig.cpp)
target_link_libraries(make-sample-rig PRIVATE anim)
set_target_properties(make-sample-rig PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# ---- tests and benchmarks --------------------------------------------------
if(ANIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ANIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---- install ---------------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS anim EXPORT libanimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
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
