# @package digital
# Exact sampled signals: wheel angles and pose without quantisation or noise (the defaults of config.yaml's
# digital block).  Select with +sensing=ideal.
