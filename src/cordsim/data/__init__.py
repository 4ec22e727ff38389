"""The data the study reads: the paper's stated numbers and digitised experimental curves."""
