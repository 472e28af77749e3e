# libFuzzer targets (ZS_FUZZ=ON, clang only; the `fuzz` preset). Every zeroset library is built
# with -fsanitize=fuzzer-no-link,address,undefined (see the top-level CMakeLists.txt); each target
# here adds libFuzzer's main. scripts/fuzz builds them and runs each for a set time on a seed
# corpus taken from the tests (fuzz/corpus/<target>, filled by scripts/fuzz).
function(zs_fuzz_target name)
  cmake_parse_arguments(F "" "" "LINK" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_LINK})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

zs_fuzz_target(fuzz_equation LINK zs_expr)
zs_fuzz_target(fuzz_scene LINK zs_scene)
zs_fuzz_target(fuzz_off LINK zs_geom)
