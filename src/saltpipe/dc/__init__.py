"""Discrete-continuum (DC) simulations (paper §2.3): DEM spheres over the rigid bumpy bed,
coupled to the horizontally averaged Stokes fluid of (2.14)-(2.16)."""
