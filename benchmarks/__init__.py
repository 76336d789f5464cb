"""frbfast benchmarks: ``python -m benchmarks [--quick] [SECTION ...]`` writes RESULTS.md and results.json."""
