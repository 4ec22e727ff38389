# `snakemake --profile config/profiles/slurm`: distribute the study over a SLURM cluster, one sbatch
# job per Snakemake job. Needs snakemake-executor-plugin-slurm (pinned in environment.lock). Set
# the account/partition for your site under default-resources below, or on the command line with
# --default-resources mem_mb=4000 runtime=30 slurm_account=... slurm_partition=... (the option
# replaces this file's default-resources, so it repeats mem_mb and runtime). docs/cluster.md: the
# rest. `snakemake -n --profile config/profiles/slurm` works without SLURM (nothing is submitted).
#
# Per-rule threads, memory (mem_mb) and wall-time limit (runtime, minutes) for the rules in
# workflow/rules/*.smk; the gap stage's rules and the impact simulations (impact_relax,
# impact_run: per mesh) set their own memory and run time in the rule. Sized from the smoke and
# study runs on the 2-core development machine (results/benchmarks/**: s, max_rss) with a 2-4x
# margin. A job asks SLURM for as many CPUs as it has threads (--cpus-per-task); simulations are
# bitwise identical for any thread count (docs/design.md), so their threads are a speed choice
# only (--max-threads caps them on small nodes). A rule missing here falls back to
# default-resources.
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
printshellcmds: true
default-resources:
  mem_mb: 4000
  runtime: 30
set-threads:
  # setup / meshes
  numba_warmup: 1
  build_mesh: 1                 # Gmsh meshing is serial here
  mesh_quality_table: 1
  # materials (single-element responses and fits: one Numba point loop each)
  virtual_cord_curves: 1
  virtual_pia_curves: 1
  fit_material: 1
  single_element_cord: 1
  single_element_pia: 1
  table1: 1
  materials_reproduction: 1
  fig4: 1
  fig5: 1
  # indentation (explicit solver: the element loop is parallel)
  indentation_run: 4
  indentation_runs_table: 1
  indentation_convergence: 1
  indentation_mass_scaling: 1
  indentation_reproduction: 1
  fig6: 1
  # impact (explicit solver)
  impact_relax: 4
  impact_run: 4
  impact_fields: 1
  lsdyna_deck: 1
  impact_runs_table: 1
  impact_qlv_reading: 1
  impact_reproduction: 1
  impact_figure: 1
  # studies (their simulations are impact_run jobs)
  study_richardson: 1
  study_table: 1
  study_figure: 1
  study_reproduction: 1
  # assembly
  reproduction_table: 1
  fig1: 1
  fig2: 1
  report: 1
set-resources:
  numba_warmup: {mem_mb: 2000, runtime: 20}          # first compile of every kernel: minutes
  build_mesh: {mem_mb: 8000, runtime: 60}            # the 0.2 mm impact quarter: ~0.8 M hexes
  mesh_quality_table: {mem_mb: 1000, runtime: 5}
  virtual_cord_curves: {mem_mb: 2000, runtime: 20}
  virtual_pia_curves: {mem_mb: 2000, runtime: 10}
  fit_material: {mem_mb: 2000, runtime: 120}         # least squares, up to max_nfev evaluations
  single_element_cord: {mem_mb: 2000, runtime: 20}
  single_element_pia: {mem_mb: 2000, runtime: 10}
  table1: {mem_mb: 1000, runtime: 5}
  materials_reproduction: {mem_mb: 1000, runtime: 5}  # smoke: 5.8 s, 148 MB
  fig4: {mem_mb: 2000, runtime: 10}
  fig5: {mem_mb: 2000, runtime: 10}
  indentation_run: {mem_mb: 4000, runtime: 360}   # 0.45 mm, to 72%
  indentation_runs_table: {mem_mb: 1000, runtime: 5}
  indentation_convergence: {mem_mb: 2000, runtime: 10}
  indentation_mass_scaling: {mem_mb: 2000, runtime: 10}
  indentation_reproduction: {mem_mb: 1000, runtime: 5}
  fig6: {mem_mb: 2000, runtime: 10}
  # impact_relax's and impact_run's mem_mb and runtime come from the rule, per mesh
  # (cordsim.studies.impact.impact_run_resources: 0.8 mm 1.1 GB / 60 min; 0.4 mm 2 GB / 16 h;
  # 0.2 mm 8.7 GB / 256 h, generous for runs to the deformation peak): a value here would give
  # every mesh the same limit
  impact_fields: {mem_mb: 4000, runtime: 30}       # smoke: 12 s, 186 MB; frames ~41 MB per run
  lsdyna_deck: {mem_mb: 2000, runtime: 10}         # smoke: 3.3 s, 171 MB
  impact_runs_table: {mem_mb: 2000, runtime: 10}
  impact_qlv_reading: {mem_mb: 2000, runtime: 10}
  impact_reproduction: {mem_mb: 2000, runtime: 10}
  impact_figure: {mem_mb: 4000, runtime: 15}          # per-element maxima of every run
  study_richardson: {mem_mb: 2000, runtime: 10}     # reads the 0.2 mm runs' datasets
  study_table: {mem_mb: 2000, runtime: 10}
  study_figure: {mem_mb: 4000, runtime: 15}
  study_reproduction: {mem_mb: 1000, runtime: 5}
  reproduction_table: {mem_mb: 1000, runtime: 5}
  fig1: {mem_mb: 2000, runtime: 10}                  # smoke: 2.8 s, 161 MB
  fig2: {mem_mb: 2000, runtime: 10}
  report: {mem_mb: 2000, runtime: 10}                # embeds every PNG (a few MB)
