"""Captions of Figures 4-18, one per kind of figure (paper.FIGURE_KINDS; ``{n}`` is the path's label)."""

from __future__ import annotations

CAPTIONS = {
    "paths_noneso": "Tracking trajectories of the {n} path without NESO (inset: the square zoomed, 0.3 m wide, "
    "in the middle of the disturbance window; dot and arrow: start pose and heading; arrowhead on the reference: "
    "direction of travel). The proposed robot first backs up: with the command filter started on the kinematic "
    "law's V_c(0) (D-INIT) its v_c turns negative within 0.1 s (z integrates -k2 atan(e_y) while e_y is large) "
    "and the dynamic law follows; started at rest (reading.filter_start=rest) it does not reverse",
    "paths_neso": "Tracking trajectories of the {n} path with NESO (inset, markers and start-up as in the figure "
    "without NESO)",
    "pose_errors": "Pose errors |e_x|, |e_y|, |e_theta| (log axes, four decades) in tracking the {n} path: (a-c) "
    "without NESO, (d-f) with NESO; grey: the disturbance window; each row shares its y-range",
    "velocity_errors": "Velocity errors |e_v|, |e_omega| (log axes) and the speed v against v_ref in tracking the "
    "{n} path: (a-c) without NESO, (d-f) with NESO; grey: the disturbance window. The proposed law's e_v stays "
    "near 1e-7 outside the window because its command V_c oscillates together with v (the limit cycle of the "
    "control figure); the oscillation shows in v",
    "control": "Armature voltages u_r, u_l of the three strategies on the {n} path: (a-c) without NESO, (d-f) with "
    "NESO; linear axes clipped to the operating range, the clipped peaks (unsaturated: the paper's runs have no "
    "limit) written in each panel; dotted: the Qbot 2's +-12 V supply; inset: the proposed law's band, a limit "
    "cycle of its sig() terms with the command filter, late in the run (frequency and peak-to-peak of the "
    "record, sampled at 100 Hz: a faster cycle would show aliased)",
}
