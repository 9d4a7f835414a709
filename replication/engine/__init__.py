"""The compiled closed loop, its integrator and parameters, and the one result type."""
