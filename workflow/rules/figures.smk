# Figures of the paper, each from the datasets it draws and nothing else.


rule fig02:
    input:
        law=rules.rebound_law.output[0],
    output:
        expand("results/figures/fig02.{ext}", ext=FIGURE_FORMATS),
    params:
        dpi=config["figures"]["dpi"],
    log:
        "logs/figures/fig02.log",
    script:
        "../scripts/fig02.py"


rule fig12:
    input:
        trajectory=rules.pt_trajectory.output[0],
    output:
        expand("results/figures/fig12.{ext}", ext=FIGURE_FORMATS),
    params:
        dpi=config["figures"]["dpi"],
    log:
        "logs/figures/fig12.log",
    script:
        "../scripts/fig12.py"


rule fig13:
    input:
        table=rules.critical_shields.output[0],
    output:
        expand("results/figures/fig13.{ext}", ext=FIGURE_FORMATS),
    params:
        dpi=config["figures"]["dpi"],
    log:
        "logs/figures/fig13.log",
    script:
        "../scripts/fig13.py"
