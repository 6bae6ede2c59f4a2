# filled in by the library's owner

# ---- Benchmarks of the registration methods (accuracy, speed, memory)
add_subdirectory(Benchmark)
