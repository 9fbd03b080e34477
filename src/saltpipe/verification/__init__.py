"""Cross-checks of saltpipe's solvers against independent codes (saltpipe.verification.lammps:
the impact shots against LAMMPS's granular DEM)."""
