# Google Benchmark programs. Speed claims come from these and from `softao render --stats-json`
# runs, as ratios measured side by side in one run (the machines are shared and noisy).
find_package(benchmark REQUIRED)
set(SOFTAO_BENCH_SCENE "${PROJECT_SOURCE_DIR}/../shared/scenes/sponza/sponza.glb" CACHE FILEPATH
    "glTF scene for the AO benchmarks (builtin:default when the file is absent)")
foreach(name bench_raster bench_ao bench_machine)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE softao::ao benchmark::benchmark softao_warnings)
  target_compile_definitions(${name} PRIVATE SOFTAO_BENCH_SCENE="${SOFTAO_BENCH_SCENE}")
endforeach()
