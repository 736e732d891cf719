# Snakemake's profile for a Slurm cluster (scripts/campaign --slurm): every job through sbatch,
# with what its rule declares: the CPUs of a rank (threads_per_rank), the MPI ranks (ntasks; the
# job starts them with mpirun -np N), the memory of all its ranks. The runs and results folders
# must be on a file system the nodes share. Adjust for a site (partition, account, time limit) in
# a copy: scripts/campaign NAME --cluster "sbatch ..." or -- --profile DIR.
cluster: "sbatch --parsable --job-name=tumble-{rule} --ntasks={resources.ranks} --cpus-per-task={resources.threads_per_rank} --mem={resources.mem_mb}M --output=slurm-{rule}-%j.out"
jobs: 50
latency-wait: 60
keep-going: true
printshellcmds: true
