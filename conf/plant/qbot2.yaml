# Table 1 of the paper (Qbot 2); r corrected from the printed "0.0.35" (D-R); k_e and I as printed (D-KE).
R: 0.115
r: 0.035
R_m: 5.39
L_m: 0.000362
I: 2.5
m: 3.82
N: 30.0
k_e: 0.00114286
k_tau: 0.1091348
