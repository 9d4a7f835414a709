# @package _global_
# What every ablation study (conf/study/<name>.yaml) shares: the sweep folder results/ablations/<name>/
# with one sub-folder per job named by its overrides (no timestamps, so Make can depend on them).
hydra:
  sweep:
    dir: results/ablations/${hydra.runtime.choices.study}
    subdir: ${short:${hydra:job.override_dirname}}
  job:
    config:
      override_dirname:
        exclude_keys: [study]
