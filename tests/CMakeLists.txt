# One gtest binary per module (tests/<module>/*_test.cpp mirrors src/<module>), so a module's
# tests build and run without the rest. Labels let ctest pick a module: ctest -L expr.
include(GoogleTest)

# zs_test_suite(module [LINK lib...]): links zs_<module> unless LINK names the libraries.
function(zs_test_suite module)
  cmake_parse_arguments(S "" "" "LINK" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  if(NOT S_LINK)
    set(S_LINK zs_${module})
  endif()
  add_executable(zs_${module}_tests ${sources})
  target_link_libraries(zs_${module}_tests PRIVATE ${S_LINK} GTest::gtest GTest::gtest_main)
  target_compile_definitions(zs_${module}_tests PRIVATE
    ZS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    ZS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ZS_BINARY="$<TARGET_FILE:zeroset>")
  gtest_discover_tests(zs_${module}_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${module})
endfunction()

zs_test_suite(core)
zs_test_suite(math)
zs_test_suite(expr)
zs_test_suite(roots)
zs_test_suite(geom)
zs_test_suite(image)
zs_test_suite(scene)
zs_test_suite(accel)
zs_test_suite(render)
zs_test_suite(app)
# Real data no one here wrote (Debian packages' meshes and images, fetched by scripts/fetch-data);
# label "realdata". The tests skip, saying why, when the data is absent.
zs_test_suite(realdata LINK zs_render)
# The extremes suite (issue 5): the cases of `zeroset stress` with their acceptance criteria.
zs_test_suite(extremes LINK zs_app)
if(TARGET zs_extremes_tests)
  add_dependencies(zs_extremes_tests zeroset)
endif()
if(TARGET zs_app_tests)
  add_dependencies(zs_app_tests zeroset)
endif()
