"""Running configurations: Hydra composition, the table runner, in-process sweeps and the Hydra CLI."""
