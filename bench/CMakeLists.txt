# Google Benchmark programs; figures go to docs/PERFORMANCE.md. Never run as tests.

add_executable(bench_loss bench_loss.cc)
target_link_libraries(bench_loss PRIVATE benchmark::benchmark motron_forecasting)
