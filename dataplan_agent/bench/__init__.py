"""Benchmark libraries behind ``dataplan bench``; ``benchmarks/*.py`` are thin scripts over them."""
