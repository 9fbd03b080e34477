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
        config=section("rebound"),
    log:
        "logs/rebound/rebound_law.log",
    benchmark:
        "benchmarks/out/rebound/rebound_law.tsv"
    script:
        "../scripts/rebound_law.py"
