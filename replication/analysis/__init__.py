"""Analysis: per-run features, the tie band, the claims ledger, the readings and their search, the theory
checks, the sensitivity and convergence studies, and the ablation studies."""
