# The motron-sim program: one verb per file, each registering its subcommand.
add_executable(motron-sim
  main.cc
)
target_link_libraries(motron-sim PRIVATE motron_sim motron_forecasting CLI11::CLI11)
# ./build/motron-sim, where the README says it is.
set_target_properties(motron-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
