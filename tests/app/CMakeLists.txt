# Test sources of tests/app are listed here.
