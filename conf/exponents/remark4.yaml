# @package reading
# D-PQ: Remark 4's exponents of the proposed sliding surface, "typically chosen" in the text
# (Table 2 prints p1 = 5/3, q1 = 7/5, the defaults).  Select with +exponents=remark4.
p1: 1.5
q1: 0.5
