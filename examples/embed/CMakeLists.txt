# Built in-tree here; examples/embed/standalone shows the same program against an installed softao.
add_executable(softao_embed_example embed.cpp)
target_link_libraries(softao_embed_example PRIVATE softao::ao softao_warnings)
