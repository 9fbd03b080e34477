# Impact shots (DEM, no fluid) and the rebound law fitted to them.


rule impact_shots:
    output:
        "results/rebound/shots.nc",
    params:
        config=section("contact", "bed", "impact_shots"),
    log:
        "logs/rebound/impact_shots.log",
    benchmark:
        "benchmarks/out/rebound/impact_shots.tsv"
    script:
        "../scripts/impact_shots.py"


rule rebound_law:
    input:
        shots=rules.impact_shots.output[0],
    output:
        "results/rebound/law.nc",
    params:
        config=rebound_fit_section(),
    log:
        "logs/rebound/rebound_law.log",
    benchmark:
        "benchmarks/out/rebound/rebound_law.tsv"
    script:
        "../scripts/rebound_law.py"


rule shot_sensitivity:
    output:
        "results/rebound/sensitivity.nc",
    params:
        config={**section("contact", "bed", "impact_shots", "impact_shots_sensitivity"),
                **rebound_fit_section()},
    log:
        "logs/rebound/shot_sensitivity.log",
    benchmark:
        "benchmarks/out/rebound/shot_sensitivity.tsv"
    script:
        "../scripts/shot_sensitivity.py"


rule shot_robustness:
    output:
        "results/rebound/robustness.nc",
    params:
        config=section("contact", "bed", "impact_shots", "impact_shots_robustness"),
    log:
        "logs/rebound/shot_robustness.log",
    benchmark:
        "benchmarks/out/rebound/shot_robustness.tsv"
    script:
        "../scripts/shot_robustness.py"
