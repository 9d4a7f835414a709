# The package's reading of every choice the paper leaves open or prints ambiguously (REPORT.md section 3).
# The configs take these values by interpolation (${reading.<key>}), so one file switches a whole reading:
# reading=literal, reading=best_fit, or any key as reading.<key>=<value>.  A key steers only the runs whose
# law or path uses it (aitsmc_* only Group 2, the exponents only the proposed law, eight_* only the eight).
aitsmc_surface: damped      # D-AITSMC  controller.dynamic.surface of Group 2: damped | printed
adaptive_law: leaky         # D-ADAPT   controller.dynamic.adaptive_law of Group 2: leaky | integral
p1: 1.6666666666666667      # D-PQ      controller.dynamic.p1 of the proposed law: 5/3 (Table 2) | 1.5 (Remark 4)
q1: 1.4                     # D-PQ      controller.dynamic.q1: 7/5 (Table 2) | 0.5 (Remark 4)
reaching: proof             # D-REACH   controller.dynamic.reaching: proof | nonsingular
edot_floor: 1.0e-3          # D-REACH   controller.dynamic.edot_floor: floor of |de| in |de|^(1-q1) [m/s, rad/s]
vc_form: exact              # D-VC      controller.kinematic.vc_form of the proposed law: exact | printed
eight_x0: 0.5               # D-EIGHT0  x of the figure-eight's initial pose [m]: 0.5 (printed) | -0.5
eight_speed: mean           # D-SPEED   trajectory.eight_speed: mean | peak
filter_start: command       # D-INIT    command_filter.start: command (V_c^raw(0)) | rest
disturbance_entry: lumped   # D-DIST    disturbance.entry: lumped | force | wheel_torque
disturbance_window: fraction   # D-DIST   disturbance.window: fraction (of the run) | seconds
disturbance_t1: 0.4         # D-DIST    disturbance.t1: window start (fraction, or [s])
disturbance_t2: 0.6         # D-DIST    disturbance.t2: window end
disturbance_sample_time: 0.1   # D-DIST disturbance.sample_time: the noise's hold [s] (Simulink's default 0.1)
laps: 1.0                   # D-TSIM    sim.laps: the run's length in laps of the reference (0.5: half a lap)
rms_position: norm          # D-RMS     rms.position: norm (eq. 44) | sum | sum_world (RMS(e_x) + RMS(e_y)) | mean_norm
