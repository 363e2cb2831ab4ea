# Benchmarks: programs that print a table (tests/bench/README.md).
