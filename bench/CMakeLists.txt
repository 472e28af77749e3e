# Google Benchmark programs (docs/architecture.md §3): built with -DZS_BUILD_BENCH=ON, i.e. the
# `bench` preset. Not tests: nothing here is run by ctest. bench/README.md says how to run them.
#
# zs_bench_eval and zs_bench_roots have their own main(): they register one benchmark per
# (type|strategy) × surface after compiling the surfaces, which a static initialiser cannot do
# safely. zs_bench_render uses BENCHMARK() and benchmark_main.
function(zs_bench name)
  cmake_parse_arguments(B "MAIN" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # "bench/surfaces.h"
  target_link_libraries(${name} PRIVATE ${B_LINK} benchmark::benchmark)
  if(B_MAIN)
    target_link_libraries(${name} PRIVATE benchmark::benchmark_main)
  endif()
endfunction()

zs_bench(zs_bench_eval   SOURCES eval_bench.cpp   LINK zs_roots zs_geom)
zs_bench(zs_bench_roots  SOURCES roots_bench.cpp  LINK zs_roots zs_geom)
zs_bench(zs_bench_surfaces_at SOURCES surfaces_at_bench.cpp LINK zs_roots zs_geom)
zs_bench(zs_bench_render SOURCES render_bench.cpp LINK zs_render MAIN)
zs_bench(zs_bench_volume SOURCES volume_bench.cpp LINK zs_render MAIN)
zs_bench(zs_bench_primary SOURCES primary_bench.cpp LINK zs_render MAIN)
zs_bench(zs_bench_triangles SOURCES triangles_bench.cpp LINK zs_render embree MAIN)
target_compile_definitions(zs_bench_triangles PRIVATE ZS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The bare-Embree comparison of issue 8 (bench/HISTORY.md, "Overhead, start-up and scaling"): a
# plain program with its own timing loop, since it alternates two renderers in one process.
add_executable(zs_bench_embree_bare embree_bare.cpp)
target_link_libraries(zs_bench_embree_bare PRIVATE zs_app)  # app/tuning: the ZS_* switches
target_compile_definitions(zs_bench_embree_bare PRIVATE ZS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The per-ray floor of an implicit scene: its rays through Embree user geometry, no root finding.
add_executable(zs_bench_floor floor.cpp)
target_link_libraries(zs_bench_floor PRIVATE zs_app)
target_compile_definitions(zs_bench_floor PRIVATE ZS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# A scene without meshes traced with and without Embree, alternately in one process.
add_executable(zs_bench_traversal traversal.cpp)
target_link_libraries(zs_bench_traversal PRIVATE zs_render)
target_compile_definitions(zs_bench_traversal PRIVATE ZS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The programs that reach the image module link its OpenImageIO side directly (CMakeLists.txt).
foreach(name zs_bench_render zs_bench_volume zs_bench_primary zs_bench_triangles zs_bench_embree_bare zs_bench_floor zs_bench_traversal)
  target_link_libraries(${name} PRIVATE zs_image_oiio)
endforeach()
