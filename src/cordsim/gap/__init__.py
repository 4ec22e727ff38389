"""Sim-to-real gap diagnosis: candidate effects (:mod:`cordsim.gap.effects`) and their use.

Entry points (docs/gap.md): :func:`cordsim.gap.diagnose.diagnose` (trials + emulators -> the
report), :func:`cordsim.gap.pipeline.diagnose_dir` (an experiment folder -> report files),
:func:`cordsim.gap.virtual_experiment.generate` (virtual trials with a hidden effect), and the
commands ``cordsim diagnose`` and ``cordsim virtual-experiment``.
"""
