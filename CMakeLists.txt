cmake_minimum_required(VERSION 3.25)
project(zeroset VERSION 0.1.0 LANGUAGES CXX)

option(ZS_BUILD_TESTS "Build the gtest suites" ON)
option(ZS_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(ZS_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(ZS_NATIVE "Tune for this CPU (-march=native)" OFF)
option(ZS_TSAN "Build with ThreadSanitizer (the tsan preset)" OFF)
option(ZS_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; ASan+UBSan)" OFF)
# ZS_PYTHON (the Python module `zeroset`, src/python/) is decided in cmake/dependencies.cmake:
# ON when pybind11 and Debian's python3-dev are found, never under a sanitizer.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(cmake/dependencies.cmake)
if(ZS_PYTHON)
  # The Python module is a shared object, which the static module libraries go into: they are
  # compiled position independent (Debian's GCC defaults to -fPIE, which a shared object cannot
  # take). -fno-semantic-interposition keeps -fPIE's inlining and direct calls between our own
  # functions: nothing interposes zeroset's symbols.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Warnings and flags shared by every zeroset target (not by the dependencies).
add_library(zs_options INTERFACE)
target_compile_options(zs_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -fno-math-errno
  # No fused multiply-adds behind our backs: the scalar interpreter rounds the same in every build
  # (also under ZS_NATIVE on a CPU with FMA), and the batched tapes' exact ops as it does; where
  # expr/batch_eval fuses (LENGTH2/3) it says so with hn::MulAdd.
  -ffp-contract=off)
if(ZS_PYTHON)
  target_compile_options(zs_options INTERFACE -fno-semantic-interposition)
endif()
if(ZS_NATIVE)
  target_compile_options(zs_options INTERFACE -march=native)
  # On a CPU with AVX-512 VNNI/VBMI2 (Zen 4/5, Ice Lake on) -march=native makes Highway's static
  # target AVX3_DL, which Highway 1.0.3 compiles only on request: without it every file that
  # includes Highway stops at "best baseline should be included in dynamic targets". The
  # targets below the static one are kept too (by default Highway drops them): the tests and
  # benchmarks run each BatchIsa (expr/batch_eval.h) by name.
  target_compile_definitions(zs_options INTERFACE HWY_WANT_AVX3_DL HWY_COMPILE_ALL_ATTAINABLE)
endif()
# Profile-guided optimisation (scripts/build-pgo): `generate` instruments the build, whose runs
# write a profile to ZS_PGO_DIR; `use` compiles the same build directory again with it, so the
# profile's file names (the objects' mangled paths) match. The same images either way: no
# fused multiply-adds are allowed, so only inlining, layout and branches change.
set(ZS_PGO "" CACHE STRING "Profile-guided optimisation: generate, use, or empty")
set(ZS_PGO_DIR "${PROJECT_BINARY_DIR}/pgo-profile" CACHE PATH "Where ZS_PGO keeps the profile")
if(ZS_PGO STREQUAL "generate")
  target_compile_options(zs_options INTERFACE -fprofile-generate -fprofile-update=atomic
    "-fprofile-dir=${ZS_PGO_DIR}")
  target_link_options(zs_options INTERFACE -fprofile-generate)
elseif(ZS_PGO STREQUAL "use")
  # Partial training: code the training never ran is optimised as without a profile. A source
  # changed since the profile was made is compiled with what still matches (a warning, not
  # GCC's default error); scripts/build-pgo makes a new one.
  target_compile_options(zs_options INTERFACE -fprofile-use -fprofile-partial-training
    "-fprofile-dir=${ZS_PGO_DIR}" -Wno-missing-profile -Wno-error=coverage-mismatch)
elseif(NOT ZS_PGO STREQUAL "")
  message(FATAL_ERROR "ZS_PGO must be generate, use or empty, not '${ZS_PGO}'")
endif()
if(ZS_SANITIZE)
  target_compile_options(zs_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(zs_options INTERFACE -fsanitize=address,undefined)
endif()
if(ZS_TSAN)
  target_compile_options(zs_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(zs_options INTERFACE -fsanitize=thread)
endif()
if(ZS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ZS_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  target_compile_options(zs_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(zs_options INTERFACE -fsanitize=address,undefined)
endif()

# One static library per module; the dependency rule of docs/architecture.md §3 is the link graph
# here.
function(zs_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(zs_${name} STATIC ${M_SOURCES})
  target_include_directories(zs_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(zs_${name} PUBLIC zs_options ${M_DEPS})
endfunction()

zs_module(core   SOURCES src/core/error.cpp src/core/stats.cpp src/core/text.cpp src/core/file.cpp
                 src/core/temp_files.cpp src/core/pages.cpp src/core/child_process.cpp
                 DEPS fmt::fmt)
zs_module(math   SOURCES src/math/math.cpp src/math/transform.cpp src/math/trackball.cpp DEPS zs_core glm::glm)
zs_module(expr   SOURCES src/expr/opcodes.cpp src/expr/parser.cpp src/expr/graph.cpp src/expr/tape.cpp
                         src/expr/eval.cpp src/expr/expand.cpp DEPS zs_math hwy::hwy)
# The batched interpreters on Google Highway: each file is compiled once per target (EMU128, SSE4,
# AVX2, AVX3) by hwy/foreach_target.h and picks one at run time, so no -march here.
target_sources(zs_expr PRIVATE src/expr/batch_eval.cpp src/expr/batch_gradient.cpp)
set_source_files_properties(src/expr/batch_eval.cpp src/expr/batch_gradient.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-trapping-math;-Wno-psabi")
# roots grows one file per strategy family; a glob keeps parallel work off one CMake line.
file(GLOB zs_roots_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/roots/*.cpp)
zs_module(roots  SOURCES ${zs_roots_sources} DEPS zs_expr Boost::headers)
zs_module(geom   SOURCES src/geom/bounds.cpp src/geom/bounds_wide.cpp src/geom/bricks.cpp src/geom/implicit.cpp src/geom/implicit_surface.cpp src/geom/mesh.cpp src/geom/off_reader.cpp
                 src/geom/mesh_import.cpp src/geom/gltf_check.cpp
                 src/geom/inr_reader.cpp src/geom/volume.cpp
                 DEPS zs_roots assimp::assimp TBB::tbb nlohmann_json::nlohmann_json)
zs_module(image  SOURCES src/image/film.cpp src/image/image_io.cpp src/image/compare.cpp
                 src/image/film_metrics.cpp src/image/heatmap.cpp src/image/image_check.cpp
                 src/image/srgb8.cpp src/image/image_file.cpp src/image/png_writer.cpp
                 DEPS zs_core glm::glm PNG::PNG ZLIB::ZLIB TBB::tbb)
# What the image module does through OpenImageIO (src/image/oiio/, behind image/image_backend.h).
# The zeroset executable does not link it: Debian's libOpenImageIO brings ~260 shared libraries
# and ~0.4 s of relocation to every process start. It loads the module zeroset-oiio.so (built
# beside it) when it first needs images (src/image/image_module.cpp); the unit tests and the
# benchmarks link zs_image_oiio, the same code, directly.
set(zs_image_oiio_sources src/image/oiio/oiio_io.cpp src/image/oiio/oiio_compare.cpp
    src/image/oiio/oiio_check.cpp src/image/oiio/oiio_draw.cpp src/image/oiio/oiio_texture.cpp
    src/image/oiio/oiio_backend.cpp src/image/oiio/oiio_linked.cpp)
add_library(zs_image_oiio OBJECT ${zs_image_oiio_sources})
target_link_libraries(zs_image_oiio PUBLIC zs_image OpenImageIO::OpenImageIO)
# The module: its own copy of the little of core and image the OpenImageIO code needs, position
# independent, every symbol hidden but the two entry points of oiio_module.cpp.
add_library(zeroset-oiio MODULE ${zs_image_oiio_sources} src/image/oiio/oiio_module.cpp
            src/image/image_io.cpp src/image/image_file.cpp src/image/png_writer.cpp
            src/image/srgb8.cpp src/image/film.cpp src/core/error.cpp
            src/core/temp_files.cpp src/core/pages.cpp src/core/child_process.cpp)
target_include_directories(zeroset-oiio PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(zeroset-oiio PRIVATE zs_options fmt::fmt glm::glm PNG::PNG ZLIB::ZLIB TBB::tbb
                      OpenImageIO::OpenImageIO)
set_target_properties(zeroset-oiio PROPERTIES PREFIX "" POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(NOT ZS_FUZZ)  # clang's ASan leaves its runtime's symbols to the executable
  target_link_options(zeroset-oiio PRIVATE -Wl,--no-undefined)
endif()
add_library(zs_image_module OBJECT src/image/image_module.cpp)
target_link_libraries(zs_image_module PUBLIC zs_image ${CMAKE_DL_LIBS})
# One file per shading model (docs/architecture.md §9), as one file per strategy family.
file(GLOB zs_shading_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/scene/shading/*.cpp)
zs_module(scene  SOURCES src/scene/scene_file.cpp src/scene/toml_reader.cpp src/scene/scene.cpp
                 src/scene/jsurf.cpp src/scene/jsurf_reader.cpp src/scene/scene_input.cpp
                 src/scene/transform_reader.cpp src/scene/object_reader.cpp src/scene/catalog.cpp
                 src/scene/volume_scene.cpp src/scene/stereo_reader.cpp src/scene/toml_limits.cpp
                 src/scene/scene_extent.cpp src/scene/scene_edit.cpp
                 src/scene/material_reader.cpp src/scene/shading_model.cpp ${zs_shading_sources}
                 DEPS zs_geom tomlplusplus::tomlplusplus)
target_compile_definitions(zs_scene PRIVATE ZS_CATALOG_DIR="${PROJECT_SOURCE_DIR}/surfaces")
zs_module(accel  SOURCES src/accel/embree_scene.cpp src/accel/object_list.cpp src/accel/user_geometry.cpp DEPS zs_geom embree)
zs_module(render SOURCES src/render/camera.cpp src/render/phong.cpp src/render/integrator.cpp
                 src/render/environment.cpp src/render/texture.cpp src/render/footprint.cpp
                 src/render/progress.cpp src/render/volume.cpp src/render/stereo.cpp
                 src/render/coherent_camera.cpp src/render/coherent_shadow.cpp
                 src/render/brick_spans.cpp DEPS zs_scene zs_accel zs_image TBB::tbb)
target_sources(zs_render PRIVATE src/render/packet.cpp)  # camera rays by Embree packets
target_sources(zs_render PRIVATE src/render/packet_shade.cpp)  # packets shaded together, packet shadow rays

zs_module(app    SOURCES src/app/render_command.cpp src/app/render_run.cpp src/app/info_command.cpp
                 src/app/compare_command.cpp src/app/compare_run.cpp src/app/compare_report.cpp src/app/compare_pareto.cpp
                 src/app/gallery_command.cpp src/app/gallery_page.cpp
                 src/app/import_command.cpp src/app/frames.cpp
                 src/app/batch_command.cpp src/app/batch_worker.cpp src/app/batch_manifest.cpp src/app/batch_results.cpp
                 src/app/batch_report.cpp src/app/junit.cpp src/app/batch_merge.cpp
                 src/app/stress_command.cpp src/app/stress_cases.cpp src/app/stress_reference.cpp
                 src/app/stress_run.cpp src/app/stress_report.cpp
                 src/app/povray_command.cpp src/app/tuning.cpp src/app/reference_strategy.cpp
                 src/app/view/view_camera.cpp src/app/view/view_session.cpp
                 src/app/view/view_frames.cpp src/app/view/view_server.cpp
                 DEPS zs_render nlohmann_json::nlohmann_json)
# zeroset view's page (HTML, CSS, JS) built into the binary as string literals.
set(zs_view_page ${PROJECT_SOURCE_DIR}/src/app/view/page/index.html
    ${PROJECT_SOURCE_DIR}/src/app/view/page/view.js ${PROJECT_SOURCE_DIR}/src/app/view/page/view.css)
set(zs_view_assets ${PROJECT_BINARY_DIR}/generated/app/view/page_assets.h)
add_custom_command(OUTPUT ${zs_view_assets}
  COMMAND ${CMAKE_COMMAND} -DOUT=${zs_view_assets} "-DINPUTS=${zs_view_page}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${zs_view_page} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding zeroset view's page" VERBATIM)
target_sources(zs_app PRIVATE ${zs_view_assets})
target_include_directories(zs_app PRIVATE ${PROJECT_BINARY_DIR}/generated)
# cpp-httplib (Debian's build: a shared library with its OpenSSL/zlib/Brotli defines, which the
# header must see the same) only in app/view/view_server.cpp and the view tests.
target_link_libraries(zs_app PRIVATE PkgConfig::HTTPLIB)
add_executable(zeroset src/app/main.cpp)
target_link_libraries(zeroset PRIVATE zs_app CLI11::CLI11)
target_link_libraries(zeroset PRIVATE zs_image_module)
add_dependencies(zeroset zeroset-oiio)  # building zeroset alone builds its image module too
install(TARGETS zeroset RUNTIME DESTINATION bin)
install(TARGETS zeroset-oiio LIBRARY DESTINATION lib/zeroset)  # where image_module.cpp looks

# The Python module `zeroset` (docs/python.md): the top layer beside app, on every module.
if(ZS_PYTHON)
  add_subdirectory(src/python)
endif()

if(ZS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ZS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ZS_FUZZ)
  add_subdirectory(fuzz)
endif()
