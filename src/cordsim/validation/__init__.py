"""The comparisons with the paper and the experiments: the reproduction table and its rows."""
