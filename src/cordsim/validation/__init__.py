"""The validation cases against the experiments: the paper's comparison rows."""
