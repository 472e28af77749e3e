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
zs_test_suite(accel LINK zs_accel zs_scene)
zs_test_suite(render)
zs_test_suite(app)
# Real data no one here wrote (Debian packages' meshes and images, fetched by scripts/fetch-data);
# label "realdata". The tests skip, saying why, when the data is absent (and fail instead under
# ZS_NO_SKIPS=1, i.e. scripts/test --no-skips, which CI runs).
zs_test_suite(realdata LINK zs_render)
# The extremes suite (issue 5): the cases of `zeroset stress` with their acceptance criteria.
zs_test_suite(extremes LINK zs_app)
if(TARGET zs_extremes_tests)
  add_dependencies(zs_extremes_tests zeroset)
endif()
if(TARGET zs_app_tests)
  add_dependencies(zs_app_tests zeroset)
  target_link_libraries(zs_app_tests PRIVATE PkgConfig::HTTPLIB)  # view_test's HTTP client
endif()
# The suites that reach the image module link its OpenImageIO side directly (CMakeLists.txt).
foreach(suite image render app realdata extremes)
  if(TARGET zs_${suite}_tests)
    target_link_libraries(zs_${suite}_tests PRIVATE zs_image_oiio)
  endif()
endforeach()

# zeroset batch over tests/scenes against the committed references (issue 7), as the README runs
# it; label "batch". The Slurm job array test (label "slurm") installs and starts a one-node Slurm
# when run as root, and skips otherwise.
add_test(NAME batch_scenes
  COMMAND zeroset batch tests/scenes --references tests/references
          -o ${CMAKE_CURRENT_BINARY_DIR}/batch_scenes --jobs 2
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(batch_scenes PROPERTIES LABELS batch TIMEOUT 300)
add_test(NAME slurm_job_array
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-test $<TARGET_FILE:zeroset> 3
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_job_array PROPERTIES LABELS slurm TIMEOUT 600 SKIP_RETURN_CODE 77)
# examples/batch/k8s-indexed-job.yaml: schema-valid batch/v1 Job, and its command run per index.
add_test(NAME k8s_indexed_job
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/k8s_job_check.py $<TARGET_FILE:zeroset>
          examples/batch/k8s-indexed-job.yaml ${CMAKE_CURRENT_SOURCE_DIR}/app/k8s_job.schema.json
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(k8s_indexed_job PROPERTIES LABELS batch TIMEOUT 300)
# The mpmath derivation of the Endraß roots that tests/roots/polynomial_test.cpp states
# (python3-mpmath, installed by scripts/setup): it reads the coefficients from the test itself.
add_test(NAME endrass_roots
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/roots/endrass_roots.py
          ${CMAKE_CURRENT_SOURCE_DIR}/roots/polynomial_test.cpp)
set_tests_properties(endrass_roots PROPERTIES LABELS roots TIMEOUT 120)
# zeroset view in headless Chromium over the DevTools protocol (python3-websocket, chromium:
# scripts/setup); label "app". Exit 77 is a skip when either is absent (a failure under
# ZS_NO_SKIPS=1). The screenshot stays in the build directory: tests/view_browser/.
# Debian's python3 first: its python3-websocket is not seen by another python3 earlier on PATH.
find_program(ZS_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ZS_SYSTEM_PYTHON)
  set(ZS_SYSTEM_PYTHON python3)
endif()
add_test(NAME view_browser
  COMMAND ${ZS_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/app/view_browser_test.py $<TARGET_FILE:zeroset>
          ${CMAKE_CURRENT_BINARY_DIR}/view_browser)
set_tests_properties(view_browser PROPERTIES LABELS app TIMEOUT 300 SKIP_RETURN_CODE 77)
# The Python module (src/python/, docs/python.md): pytest files tests/python/test_*.py, one ctest
# each, label "python", with Debian's python3 (ZS_PYTHON_EXECUTABLE) importing the module from
# build/<preset>/python. run_pytest.py exits 77, a skip, when pytest or numpy is missing or a test
# skipped for a tool (a failure under ZS_NO_SKIPS=1). Without the module (no pybind11-dev) one
# test says so and skips, so that --no-skips fails; the sanitizer builds leave the module out
# on purpose (cmake/dependencies.cmake) and register nothing.
if(ZS_PYTHON)
  file(GLOB zs_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${zs_python_tests})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python_${test_name}
      COMMAND ${ZS_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.py ${test_file}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_${test_name} PROPERTIES LABELS python TIMEOUT 120
      SKIP_RETURN_CODE 77
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;ZS_BINARY=$<TARGET_FILE:zeroset>;ZS_SOURCE_DIR=${PROJECT_SOURCE_DIR};ZS_BUILD_DIR=${PROJECT_BINARY_DIR};ZS_CMAKE=${CMAKE_COMMAND}")
  endforeach()
elseif(NOT ZS_SANITIZE AND NOT ZS_TSAN AND NOT ZS_FUZZ)
  add_test(NAME python_module
    COMMAND sh -c "echo 'skipped: ZS_PYTHON is off: -DZS_PYTHON=OFF, or pybind11-dev or python3-dev was missing at configure time (scripts/setup)'; exit 77")
  set_tests_properties(python_module PROPERTIES LABELS python SKIP_RETURN_CODE 77)
endif()
