# Periodic-trajectory (PT) model: the analytical family of each case, its stability,
# the critical Shields number and the trajectory of figure 12.


rule pt_analytic:
    input:
        unpack(rebound_law_input),
    output:
        "results/pt_analytic/{case}.nc",
    params:
        config=lambda wc: {"case": pt_case_entry(next(c for c in cases(config) if c.name == wc.case)),
                           **section("rebound")},
    log:
        "logs/pt_analytic/{case}.log",
    benchmark:
        bench("pt_analytic", "{case}", jobs=[{"case": c} for c in CASES])
    script:
        "../scripts/pt_analytic.py"


rule critical_shields:
    input:
        unpack(rebound_law_input),
    output:
        "results/pt_analytic/critical_shields.nc",
    params:
        config=section("critical_shields", "rebound"),
    log:
        "logs/pt_analytic/critical_shields.log",
    benchmark:
        bench("critical_shields")
    script:
        "../scripts/critical_shields.py"


rule pt_trajectory:
    input:
        unpack(rebound_law_input),
    output:
        "results/pt_analytic/trajectory.nc",
    params:
        config=section("trajectory", "rebound"),
    log:
        "logs/pt_analytic/trajectory.log",
    benchmark:
        bench("pt_trajectory")
    script:
        "../scripts/pt_trajectory.py"


rule pt_numeric:
    input:
        unpack(rebound_law_input),
    output:
        "results/pt_numeric/{case}.nc",
    params:
        config=lambda wc: {"case": pt_case_entry(next(c for c in cases(config) if c.name == wc.case)),
                           **section("rebound")},
    log:
        "logs/pt_numeric/{case}.log",
    benchmark:
        bench("pt_numeric", "{case}", jobs=[{"case": c} for c in CASES])
    script:
        "../scripts/pt_numeric.py"


rule stability:
    input:
        unpack(_stability_dc),
        analytic=rules.pt_analytic.output[0],
        numeric=rules.pt_numeric.output[0],
    output:
        "results/stability/{case}.nc",
    params:
        config=lambda wc: {"case": wc.case},
    log:
        "logs/stability/{case}.log",
    benchmark:
        bench("stability", "{case}", jobs=[{"case": c} for c in CASES])
    script:
        "../scripts/stability.py"


rule pt_extremes:
    input:
        unpack(rebound_law_input),
    output:
        "results/convergence/pt_numeric_extremes.nc",
    params:
        config=section("rebound", "pt_numeric", "pt_extremes"),
    log:
        "logs/convergence/pt_numeric_extremes.log",
    benchmark:
        bench("pt_extremes")
    script:
        "../scripts/pt_extremes.py"
