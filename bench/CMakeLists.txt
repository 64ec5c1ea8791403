# Benchmarks: -O3 -march=native, Google Benchmark.
