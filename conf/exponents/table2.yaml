# @package reading
# D-PQ: Table 2's exponents p1 = 5/3, q1 = 7/5, which are the defaults of conf/reading/default.yaml; this
# option sets nothing, so that a sweep can name both sets (+exponents=table2,remark4).
