# numba's kernels compiled once into its cache before the jobs that use them (which would
# otherwise each compile them side by side: 20 s for the DC kernel, 12 s for the shots')


rule compile_kernels:
    output:
        "results/numba/{kernels}.txt",
    log:
        "logs/numba/{kernels}.log",
    benchmark:
        bench("compile_kernels", "{kernels}", jobs=[{"kernels": k} for k in ("dc", "shots")])
    wildcard_constraints:
        kernels="dc|shots",
    script:
        "../scripts/compile_kernels.py"


#: the input that makes a job wait for its kernels (compile_kernels); ancient: its date
#: never makes the job out of date (rebuilding the record does not re-run the DC grid)
DC_KERNELS = ancient("results/numba/dc.txt")
SHOT_KERNELS = ancient("results/numba/shots.txt")
