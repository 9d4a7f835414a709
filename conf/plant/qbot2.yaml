# Table 1 of the paper (Qbot 2): the defaults of model/plant.py PlantParams (r corrected from the printed
# "0.0.35", D-R; k_e and I as printed, D-KE).  Another robot: a file beside this one with what differs.
