# Benchmark programs: each prints JSON with the machine and build it ran on.
