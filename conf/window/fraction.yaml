# @package reading
# D-DIST: the window as fractions of the run, [0.4, 0.6) (the default of conf/reading/default.yaml); this option
# sets nothing, so that a sweep can name both (+window=fraction,seconds).
