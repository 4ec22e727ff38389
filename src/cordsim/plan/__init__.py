"""The workflow's side of the stages: each stage's plan as its rules read it (one module per
stage, registered in :class:`cordsim.plan.targets.Stages`), the checks before the DAG and the
source hashes (:mod:`cordsim.plan.common`), the run estimate, the warm-up."""
