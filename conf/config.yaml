# Base configuration of one closed-loop run (Section 4 of the paper).  Every parameter's default lives in
# its dataclass field (replication/model/*.py, replication/engine/params.py) and reaches Hydra as the
# config `base` (running/compose.py register_defaults); this file sets only what is composed: the groups,
# the readings of the paper's open choices, the run's speed and folder.  D-... tags: REPORT.md's deviations.
defaults:
  - base     # every block's defaults, from the dataclasses (`python -m replication simulate --help` lists them)
  - _self_   # then this file; a config group may then override its values (reading=digital_1khz sets digital, sim)
  - plant: qbot2
  - trajectory: circle
  - controller: proposed
  - reading: default   # the open choices of the paper (conf/reading/default.yaml)
  - override hydra/launcher: batch   # sweeps in this process (hydra_plugins/replication_launcher); also local, slurm
  - override hydra/sweeper: batch    # the basic sweeper without its 0.1 s-per-job up-front composition
  - override hydra/job_logging: stdout   # no log files in the output folders

speed_level: 1    # which of the path's speed levels (trajectory.speeds) to run: 0, 1 or 2
speed: ${pick:${trajectory.speeds},${speed_level}}   # reference speed [m/s] (D-SPEED); may be set directly

disturbance:      # Section 4.1 (D-DIST): where it enters, when, and how often the noise is drawn
  entry: ${reading.disturbance_entry}   # the options: model/disturbance.py
  window: ${reading.disturbance_window}
  t1: ${reading.disturbance_t1}
  t2: ${reading.disturbance_t2}
  sample_time: ${reading.disturbance_sample_time}
command_filter:   # source of V_c, dV_c/dt, d2V_c/dt2 (D-VCDOT)
  start: ${reading.filter_start}   # D-INIT
sim:
  laps: ${reading.laps}   # D-TSIM
rms:              # how eq. (44) is evaluated (D-RMS; the options: model/metrics.py)
  position: ${reading.rms_position}

# The table cell a run belongs to. Only the table runner (replication batch, what make uses) writes
# ${out_dir}/${run_name}/; a single run writes ${out_dir}/${run_name}_<hash of its resolved config>/ and a
# sweep job ${out_dir}/${run_name}_<its overrides>/, so neither can replace a table cell's file.
run_name: ${trajectory.name}_${controller.name}_v${speed}_neso${neso}
out_dir: results/runs

hydra:
  run:
    dir: ${out_dir}
  sweep:
    dir: ${out_dir}
    subdir: ${short:${run_name}_${hydra:job.override_dirname}}   # names over 200 bytes end in a hash
  output_subdir: null
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [experiment, out_dir]
  help:
    app_name: replication simulate
    header: |
      python -m replication simulate [key=value ...]      one closed-loop run (Zhao et al. 2025, Section 4)
      python -m replication simulate -m key=a,b ...       a sweep (hydra/launcher=batch: in this process)
      Exit status: 0 done, 1 diverged, 2 bad input, 3 a sweep in which some jobs failed.
    template: |
      ${hydra.help.header}
      ${parameters_help:}

      Every key is checked before any simulation; REPORT.md section 3 explains the D-... choices.
      ${hydra.help.footer}
