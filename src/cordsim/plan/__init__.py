"""The workflow's side of the stages: which runs there are, the run estimate, the warm-up."""
