# Benchmarks that need the engine's functions, not just edsim (bench/*.sh time the binary).
add_executable(growth_bench growth.cpp)
target_link_libraries(growth_bench PRIVATE engine analysis)
