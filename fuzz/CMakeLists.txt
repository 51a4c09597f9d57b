# libFuzzer targets, built only with -DGRASPLESS_FUZZ=ON and clang (tools/build fuzz). Each takes
# arbitrary bytes and must end in a result or an InputError: anything else (a crash, a sanitizer
# report, another exception) is a finding. Seeds are in corpus/<target>/, inputs that once failed
# in regressions/<target>/ (also replayed by the unit test tests/tools/fuzz_regressions_test.cpp).
# fuzz_targets builds the three in one parallel make run (tools/build fuzz).
add_custom_target(fuzz_targets)
foreach(target scene_parser plan_parser finger_argument)
  add_executable(fuzz_${target} ${target}_fuzzer.cpp)
  add_dependencies(fuzz_targets fuzz_${target})
  target_link_libraries(fuzz_${target} PRIVATE model graspless_build_flags)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_finger_argument PRIVATE cli_arguments)
