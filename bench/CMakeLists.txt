# Google Benchmark programs; figures go to docs/PERFORMANCE.md. Never run as tests.
