# Test sources of tests/engine are listed here.
