# Catch2 2.x test programs, one per area, each registered with ctest under a label.
# Tests that need ../shared scenes or an optional dependency are registered only when it is
# present (Catch2 2 has no run-time skip); configure prints what was left out.
find_package(Catch2 2 REQUIRED)

set(SOFTAO_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder (scenes, peers)")
set(SOFTAO_ASSIMP_GLTF_DIR "/usr/share/assimp/models/glTF2" CACHE PATH "Debian assimp-testmodels glTF2 folder")

add_library(softao_test_main STATIC test_main.cpp test_util.cpp)
target_link_libraries(softao_test_main PUBLIC Catch2::Catch2 softao::ao softao_warnings)
target_include_directories(softao_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(softao_test_main PUBLIC
  SOFTAO_SHARED_DIR="${SOFTAO_SHARED_DIR}" SOFTAO_ASSIMP_GLTF_DIR="${SOFTAO_ASSIMP_GLTF_DIR}"
  SOFTAO_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

# softao_add_test(NAME LABEL src...)
function(softao_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE softao_test_main)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${label}")
endfunction()

softao_add_test(test_raster "raster;threads" test_raster.cpp)
softao_add_test(test_threads "threads" test_threads.cpp)
