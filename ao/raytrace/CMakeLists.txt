# softao::raytrace — the Embree 3 ray-traced reference AO (CONTRACT.md's k_A, estimated by
# cosine-weighted hemisphere rays). Optional: added by ao/CMakeLists.txt only when Embree is found.
add_library(softao_raytrace
  src/embree_ao.cpp
)
add_library(softao::raytrace ALIAS softao_raytrace)
set_target_properties(softao_raytrace PROPERTIES OUTPUT_NAME softao_raytrace EXPORT_NAME raytrace
  VERSION ${PROJECT_VERSION} SOVERSION ${SOFTAO_SOVERSION})
target_include_directories(softao_raytrace
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_link_libraries(softao_raytrace PUBLIC softao_ao
  PRIVATE embree $<BUILD_INTERFACE:softao_warnings>)
# Lets the CLI and embedders know at compile time that make_embree_ao() exists.
target_compile_definitions(softao_raytrace PUBLIC SOFTAO_HAVE_EMBREE=1)
softao_kernel_flags(softao_raytrace)
# Per-vertex AO: the baker (softao bake) and the --ao baked pass (softao/vertex_ao.hpp).
target_sources(softao_raytrace PRIVATE src/embree_world.cpp src/vertex_bake.cpp src/baked_ao.cpp)
