# Google Benchmark programs; figures go to docs/PERFORMANCE.md. Never run as tests.

add_executable(bench_loss bench_loss.cc)
target_link_libraries(bench_loss PRIVATE benchmark::benchmark motron_forecasting)

add_executable(bench_train bench_train.cc)
target_link_libraries(bench_train PRIVATE benchmark::benchmark motron_forecasting)

add_executable(bench_replay bench_replay.cc)
target_link_libraries(bench_replay PRIVATE benchmark::benchmark motron_sim)
target_compile_definitions(bench_replay PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  MOTRON_SHARED_DATA="${MOTRON_SHARED_DATA}")

add_executable(bench_forecaster bench_forecaster.cc)
target_link_libraries(bench_forecaster PRIVATE benchmark::benchmark motron_forecasting)

add_executable(bench_import bench_import.cc)
target_link_libraries(bench_import PRIVATE benchmark::benchmark motron_sim)
target_compile_definitions(bench_import PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  MOTRON_SHARED_DATA="${MOTRON_SHARED_DATA}")

add_executable(bench_render bench_render.cc)
target_link_libraries(bench_render PRIVATE benchmark::benchmark motron_render)
target_compile_definitions(bench_render PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(bench_scenario bench_scenario.cc)
target_link_libraries(bench_scenario PRIVATE benchmark::benchmark motron_scenarios)
target_compile_definitions(bench_scenario PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
