# The `softao` command: render, compare, sweep, bake, view. Always builds; subcommands whose
# optional dependency is missing report it in one line.
add_executable(softao
  main.cpp
)
target_link_libraries(softao PRIVATE softao::ao softao_warnings)
target_compile_definitions(softao PRIVATE SOFTAO_VERSION="${PROJECT_VERSION}")
