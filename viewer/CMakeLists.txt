# The `softao` command: render, compare, sweep, bake, view. Always builds; subcommands whose
# optional dependency is missing report it in one line.
add_executable(softao
  main.cpp
  options.cpp
  render_setup.cpp
  cmd_render.cpp
  outputs.cpp
  stats_json.cpp
  raytrace_hook.cpp
)
target_link_libraries(softao PRIVATE softao::ao softao_warnings)
target_compile_definitions(softao PRIVATE SOFTAO_VERSION="${PROJECT_VERSION}")
# The Embree reference AO, when ao/raytrace built it (SOFTAO_WITH_EMBREE and Embree found).
if(TARGET softao_raytrace)
  target_link_libraries(softao PRIVATE softao::raytrace)
endif()
target_sources(softao PRIVATE cmd_compare.cpp)  # softao compare (error metrics)
# softao view: the interactive SDL2 viewer (SOFTAO_WITH_SDL2 and SDL2 found). Without SDL2 the
# `view` entry in main.cpp reports that this build has none.
if(SOFTAO_WITH_SDL2)
  find_package(SDL2 CONFIG QUIET)
endif()
if(SOFTAO_WITH_SDL2 AND TARGET SDL2::SDL2)
  target_sources(softao PRIVATE view_main.cpp view_window.cpp view_camera.cpp view_overlay.cpp
                                view_state.cpp)
  target_compile_definitions(softao PRIVATE SOFTAO_HAVE_SDL2)
  target_link_libraries(softao PRIVATE SDL2::SDL2)
  set_property(GLOBAL PROPERTY SOFTAO_VIEWER_HAS_SDL2 ON)  # tests/ registers the Xvfb test
else()
  message(STATUS "softao: SDL2 not found or SOFTAO_WITH_SDL2 off, 'softao view' left out (install libsdl2-dev)")
endif()
# softao sweep (error against run time, plots) and softao bake (per-vertex AO, needs Embree).
target_sources(softao PRIVATE cmd_sweep.cpp sweep_plot.cpp sweep_canvas.cpp cmd_bake.cpp)
