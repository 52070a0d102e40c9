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
# Sanitizer builds leave out the largest images (they run in the Release build).
if(SOFTAO_SKIP_LARGE_TESTS)
  target_compile_definitions(softao_test_main PUBLIC SOFTAO_SKIP_LARGE_TESTS=1)
endif()

# softao_add_test(NAME LABEL src...)
function(softao_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE softao_test_main)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${label}")
endfunction()

softao_add_test(test_raster "raster;threads" test_raster.cpp)
softao_add_test(test_raster_fastpath "raster;threads" test_raster_fastpath.cpp)
softao_add_test(test_threads "threads" test_threads.cpp)
softao_add_test(test_camera "camera" test_camera.cpp)
softao_add_test(test_metrics "ao" test_metrics.cpp)
# test_metrics also runs `softao compare` on PFMs it writes.
target_compile_definitions(test_metrics PRIVATE SOFTAO_CLI_PATH="$<TARGET_FILE:softao>")
add_dependencies(test_metrics softao)
if(TARGET softao_raytrace)
  softao_add_test(test_raytrace "raytrace" test_raytrace.cpp)
  target_link_libraries(test_raytrace PRIVATE softao::raytrace)
else()
  message(STATUS "softao: test_raytrace not registered (no Embree)")
endif()
softao_add_test(test_image_io "io" test_image_io.cpp)
# The CLI tests run the built `softao` binary.
softao_add_test(test_cli "cli" test_cli.cpp)
target_compile_definitions(test_cli PRIVATE SOFTAO_CLI_PATH="$<TARGET_FILE:softao>")
add_dependencies(test_cli softao)

# Scene loading: builtin scenes, the glTF loader; real files only where they are installed.
softao_add_test(test_scenes "scene" test_scenes.cpp)
if(EXISTS "${SOFTAO_SHARED_DIR}/scenes/sponza/sponza.glb")
  target_compile_definitions(test_scenes PRIVATE SOFTAO_HAVE_SPONZA=1)
else()
  message(STATUS "softao: ${SOFTAO_SHARED_DIR}/scenes/sponza/sponza.glb not found, sponza scene test left out")
endif()
softao_add_test(test_gltf "scene" test_gltf.cpp)
if(EXISTS "${SOFTAO_ASSIMP_GLTF_DIR}")
  target_compile_definitions(test_gltf PRIVATE SOFTAO_HAVE_ASSIMP_MODELS=1)
else()
  message(STATUS "softao: ${SOFTAO_ASSIMP_GLTF_DIR} not found, assimp glTF model test left out")
endif()
softao_add_test(test_ao "ao" test_ao.cpp)
softao_add_test(test_blur "ao" test_blur.cpp)
# Half- and quarter-resolution AO; its CLI section runs the `softao` binary.
softao_add_test(test_ao_resolution "ao" test_ao_resolution.cpp)
target_compile_definitions(test_ao_resolution PRIVATE SOFTAO_CLI_PATH="$<TARGET_FILE:softao>")
add_dependencies(test_ao_resolution softao)

# Hostile input (glTF files, flags) and stiff numerics; also runs the `softao` binary.
softao_add_test(test_hostile "hostile" test_hostile.cpp)
target_compile_definitions(test_hostile PRIVATE SOFTAO_CLI_PATH="$<TARGET_FILE:softao>")
add_dependencies(test_hostile softao)
if(SOFTAO_FUZZ)
  add_subdirectory(fuzz)
endif()
# softao view: the window-free parts always (font, overlay, camera, keys, printed flags); the
# real window under Xvfb ([.xvfb], its own ctest entry test_view_xvfb) only with SDL2 and xvfb-run.
set(SOFTAO_VIEWER_DIR ${PROJECT_SOURCE_DIR}/viewer)
softao_add_test(test_view "view" test_view.cpp ${SOFTAO_VIEWER_DIR}/view_camera.cpp
  ${SOFTAO_VIEWER_DIR}/view_overlay.cpp ${SOFTAO_VIEWER_DIR}/view_state.cpp
  ${SOFTAO_VIEWER_DIR}/options.cpp ${SOFTAO_VIEWER_DIR}/render_setup.cpp)
target_include_directories(test_view PRIVATE ${SOFTAO_VIEWER_DIR})
target_compile_definitions(test_view PRIVATE SOFTAO_CLI_PATH="$<TARGET_FILE:softao>")
add_dependencies(test_view softao)
get_property(softao_viewer_has_sdl2 GLOBAL PROPERTY SOFTAO_VIEWER_HAS_SDL2)
find_program(SOFTAO_XVFB_RUN xvfb-run)
if(softao_viewer_has_sdl2)
  target_compile_definitions(test_view PRIVATE SOFTAO_VIEW_HAVE_SDL2=1)
  if(SOFTAO_XVFB_RUN)
    target_compile_definitions(test_view PRIVATE SOFTAO_XVFB_RUN="${SOFTAO_XVFB_RUN}")
    add_test(NAME test_view_xvfb COMMAND test_view "[xvfb]")
    set_tests_properties(test_view_xvfb PROPERTIES LABELS "view")
  else()
    message(STATUS "softao: xvfb-run not found, the viewer window test (test_view_xvfb) left out")
  endif()
else()
  message(STATUS "softao: no SDL2 viewer, the viewer window test (test_view_xvfb) left out")
endif()

# softao sweep: table/plot code always; the command itself only with Embree (the reference).
softao_add_test(test_sweep "sweep" test_sweep.cpp ${PROJECT_SOURCE_DIR}/viewer/sweep_plot.cpp
                ${PROJECT_SOURCE_DIR}/viewer/sweep_canvas.cpp)
target_include_directories(test_sweep PRIVATE ${PROJECT_SOURCE_DIR}/viewer)
target_compile_definitions(test_sweep PRIVATE SOFTAO_CLI_PATH="$<TARGET_FILE:softao>")
add_dependencies(test_sweep softao)
# softao bake / --ao baked: the GLB writer and loader round trip always; baking with Embree.
softao_add_test(test_bake "bake" test_bake.cpp)
target_compile_definitions(test_bake PRIVATE SOFTAO_CLI_PATH="$<TARGET_FILE:softao>")
add_dependencies(test_bake softao)
if(TARGET softao_raytrace)
  target_compile_definitions(test_sweep PRIVATE SOFTAO_SWEEP_CLI=1)
  target_link_libraries(test_bake PRIVATE softao::raytrace)
else()
  message(STATUS "softao: sweep and bake command tests left out (no Embree)")
endif()
