# Test sources of tests/guidance are listed here.
