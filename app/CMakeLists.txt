add_executable(caldem
  caldem_main.cpp
  command_run.cpp
  command_bench.cpp
)
target_link_libraries(caldem PRIVATE caldem_core)
