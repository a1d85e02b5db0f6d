# A Snakemake profile for a Slurm cluster (Snakemake 7.19+, Debian 12 has 7.21):
#   cd COHORT_DIR && snakemake --profile /path/to/examples/cohort/slurm
# Each rule instance becomes one sbatch job with the rule's threads and mem_mb; set your account
# and partition here. With Snakemake 8 and later, replace `slurm: true` by `executor: slurm`
# (pip install snakemake-executor-plugin-slurm).
slurm: true
jobs: 50                 # builds in the queue at once
latency-wait: 60         # shared file systems show a job's files late
rerun-incomplete: true
default-resources:
  - slurm_account=CHANGE_ME
  - slurm_partition=CHANGE_ME
  - runtime=120          # minutes: a third-trimester build with fat takes about 10
  - mem_mb=8000
