# What Valance & Berzi (J. Fluid Mech. 2022) state in words or numbers, with where: the
# report (saltpipe.report) sets saltpipe's results beside these. Not a config: these are
# the paper's, not settings. (The paper's rebound-law coefficients are rebound.paper in
# the config and paper_* in results/rebound/law.nc.)
normal_restitution:
  value: 0.88
  source: "Table 1 (e_n against the bed)"
dc_over_pt_height_small_hold_up:
  value: 0.5
  # "roughly": taken as within 30 % of the value (the report's verdicts)
  tolerance: 0.3
  source: "section 3.1, figure 5: DC H and L 'roughly half' of the PT's at small M"
domain_length_factor:
  value: 4
  source: "section 2.3: 'a fourfold increase in the streamwise length ... negligible influence'"
family_split_height:
  value: 15
  source: "section 3.3, figure 9: the two families split at H = 15 d, at M = 1.2e-2"
low_family_flux_share:
  value: "negligible"
  source: "section 3.3: 'the negligible contribution of the less energetic saltating particles to the total transport'"
deposition_at_flux_maximum:
  value: "the maximum flux of the DC runs is where deposition starts"
  source: "section 3.1, figure 3"
dc_upper_branch_only:
  value: "DC runs follow the upper (stable) branch of Q(M) only"
  source: "section 3.1, figure 3"
