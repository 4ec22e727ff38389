"""The report, the reproduction table and the figures."""
