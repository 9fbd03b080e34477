# numba's kernels compiled once into its cache before the jobs that use them (which would
# otherwise each compile them side by side: 20 s for the DC kernel, 12 s for the shots';
# the DC loop with collisions between particles, 60-80 s, only for a config that collides;
# the collision-free loop with the sparse fluid solve, ~12 s, only for a config that uses it)
KERNEL_SETS = (
    ["dc", "shots"]
    + (["dc_collisions"] if COLLISIONS_USED else [])
    + (["dc_sparse"] if SPARSE_USED else [])
)


rule compile_kernels:
    output:
        "results/numba/{kernels}.txt",
    log:
        "logs/numba/{kernels}.log",
    benchmark:
        bench(
            "compile_kernels",
            "{kernels}",
            jobs=[{"kernels": k} for k in KERNEL_SETS],
        )
    wildcard_constraints:
        kernels="dc|dc_collisions|dc_sparse|shots",
    script:
        "../scripts/compile_kernels.py"


#: the input that makes a job wait for its kernels (compile_kernels); ancient: its date
#: never makes the job out of date (rebuilding the record does not re-run the DC grid)
DC_KERNELS = ancient("results/numba/dc.txt")
SHOT_KERNELS = ancient("results/numba/shots.txt")
COLLISION_KERNELS = ancient("results/numba/dc_collisions.txt")
SPARSE_KERNELS = ancient("results/numba/dc_sparse.txt")
