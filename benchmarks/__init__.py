"""Performance benchmarks (issue 5): `make bench` runs bench.py."""
