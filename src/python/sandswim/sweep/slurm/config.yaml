# Snakemake 7 profile for a SLURM cluster: `python3 -m sandswim sweep --cluster slurm ...`
# passes `--profile` this folder to snakemake.  Each run is one batch job; a
# LAMMPS run asks for `ranks` MPI tasks (the sweep profile's engines.lammps.ranks)
# and runs under mpirun inside its allocation.  Edit the partition/account lines
# for your site (or copy this folder and pass --cluster PATH).
cluster: "sbatch --job-name=sandswim-{rule} --ntasks={resources.ranks} --cpus-per-task=1 --time={resources.runtime} --output=slurm-%j.log"
default-resources:
  - ranks=1
  - runtime=720
jobs: 200
latency-wait: 60
keep-going: true
rerun-incomplete: true
printshellcmds: true
