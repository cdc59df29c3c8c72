"""Studies: one function per analysis behind a figure or table, each returning a frozen result."""
