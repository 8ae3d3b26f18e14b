# libFuzzer harnesses for the project's file parsers (docs/FUZZING.md). Built only with
# -DMOTRON_FUZZ=ON and clang, in their own tree: scripts/fuzz.sh configures build-fuzz and builds
# only the chosen fuzz_NAME targets and fuzz_make_seeds (motron_fuzzers builds them all).
# The libraries are compiled with -fsanitize=fuzzer-no-link,address,undefined (top-level
# CMakeLists.txt); only the harnesses link libFuzzer's main.
add_library(motron_fuzz_util STATIC fuzz_util.cc)
target_include_directories(motron_fuzz_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motron_fuzz_util PUBLIC motron_forecasting)
target_compile_definitions(motron_fuzz_util PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_custom_target(motron_fuzzers)

# motron_add_fuzzer(NAME LIBS...): fuzz_NAME from fuzz_NAME.cc.
function(motron_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE motron_fuzz_util ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(motron_fuzzers fuzz_${name})
endfunction()

motron_add_fuzzer(bvh motron_sim)
motron_add_fuzzer(h36m motron_sim)
motron_add_fuzzer(clip motron_forecasting)
motron_add_fuzzer(checkpoint motron_forecasting)
motron_add_fuzzer(config_yaml motron_config)
motron_add_fuzzer(scenario_yaml motron_scenarios)
motron_add_fuzzer(study_yaml motron_scenarios)

add_executable(fuzz_make_seeds make_seeds.cc)
target_link_libraries(fuzz_make_seeds PRIVATE motron_forecasting)
add_dependencies(motron_fuzzers fuzz_make_seeds)
