# Base configuration of one closed-loop run (Section 4 of the paper).
# Every key maps onto a field of replication/params.py; D-... tags refer to REPORT.md's deviations.
defaults:
  - _self_   # first: a config group may then override this file's values (reading=digital_1khz sets digital, sim)
  - plant: qbot2
  - trajectory: circle
  - controller: proposed
  - reading: default   # the open choices of the paper (conf/reading/default.yaml)
  - override hydra/launcher: batch   # sweeps in this process (hydra_plugins/replication_launcher); also local, slurm
  - override hydra/sweeper: batch    # the basic sweeper without its 0.1 s-per-job up-front composition
  - override hydra/job_logging: stdout   # no log files in the output folders

speed_level: 1    # which of the path's three paper speeds (trajectory.speeds) to run: 0, 1 or 2
speed: ${pick:${trajectory.speeds},${speed_level}}   # reference speed [m/s] (D-SPEED); may be set directly
neso: true        # NESO feedforward compensation (-x3^) on/off; the observer always runs
seed: 0           # disturbance noise seed

mismatch:         # true robot vs the controllers' model (beyond the paper): m_true = m * m_factor
  m_factor: 1.0
  I_factor: 1.0

observer:         # NESO, eqs (24)-(25), Remark 3
  omega0: 150.0
  fal_alpha: 0.5
  fal_sigma: 1.0  # not given in the paper (D-FAL)

disturbance:      # Section 4.1 (D-DIST)
  enabled: true
  entry: ${reading.disturbance_entry}   # where the disturbance enters (D-DIST; the options: params.DisturbanceParams)
  mean: 5.0
  variance: 0.1
  sample_time: 0.1
  t1: 0.4         # window start, fraction of the run
  t2: 0.6         # window end, fraction of the run

command_filter:   # source of V_c, dV_c/dt, d2V_c/dt2 (D-VCDOT)
  omega: 200.0
  start: ${reading.filter_start}   # D-INIT

digital:          # a digital implementation (beyond the paper): 0 = continuous controller as in the paper
  sample_time: 0.0          # controller period [s]
  dvdt_source: measured     # dV/dt for g_m and the NESO: measured | neso | difference (D-VDOT)
  dvdt_filter: 0.2          # bandwidth x sample_time of the encoder-velocity difference's filter
  encoder_counts: 0.0       # counts per wheel revolution (0: exact); Qbot 2 (Kobuki): 2578.33
  pose_noise_xy: 0.0        # [m] sd of the measured x, y
  pose_noise_theta: 0.0     # [rad] sd of the measured heading
  actuator_lag: 0.0         # [s] motor-driver time constant (0: none)

sim:
  step: 1.0e-3    # fixed RK4 step [s] (D-STEP, see results/convergence.csv: python -m replication.convergence)
  laps: 1.0       # duration in laps of the reference (D-TSIM)
  record_dt: 0.01
  u_max: .inf     # armature-voltage limit [V]; none in the paper
  divergence_limit: 1.0e6

# The table cell a run belongs to. Only the table runner (replication.batch, what make uses) writes
# ${out_dir}/${run_name}/; a single run writes ${out_dir}/${run_name}_<hash of its resolved config>/ and a
# sweep job ${out_dir}/${run_name}_<its overrides>/, so neither can replace a table cell's file.
run_name: ${trajectory.name}_${controller.name}_v${speed}_neso${neso}
out_dir: results/runs

hydra:
  run:
    dir: ${out_dir}
  sweep:
    dir: ${out_dir}
    subdir: ${run_name}_${hydra:job.override_dirname}
  output_subdir: null
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [experiment, out_dir]
  help:
    app_name: replication.simulate
    header: |
      python -m replication.simulate [key=value ...]      one closed-loop run (Zhao et al. 2025, Section 4)
      python -m replication.simulate -m key=a,b ...       a sweep (hydra/launcher=batch: in this process)
      Exit status: 0 done, 1 diverged, 2 bad input, 3 a sweep in which some jobs failed.
    template: |
      ${hydra.help.header}
      == Configuration groups (group=option) ==
      $APP_CONFIG_GROUPS
      ${parameters_help:}

      Every key is checked before any simulation; REPORT.md section 3 explains the D-... choices.
      ${hydra.help.footer}
