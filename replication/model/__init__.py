"""The paper's model and laws (numba-compiled right-hand sides) and the parameter blocks beside them."""
