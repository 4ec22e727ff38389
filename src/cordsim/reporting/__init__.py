"""The study report and the figures."""
