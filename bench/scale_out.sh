#!/usr/bin/env bash
# Strong and weak scaling of the petsc backend on 1 and 2 ranks, against the serial kernel
# measured in the same run (docs/scale-out.md). Prints one line per run:
#   kind ranks states nonzeros  s/sweep  s/ksp-iteration  bytes/rank(max)  halo(total)
# and the ratio of the distributed sweep to the serial one. Times are wall-clock on whatever
# else the machine is doing: on a shared machine, compare ratios within one run only.
# Usage: bench/scale_out.sh [BUILD_DIR] [STATES]
set -euo pipefail
build=${1:-build/release}
states=${2:-400000}
mdplab=$build/mdplab
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
model() { echo "random:states=$1,actions=4,branching=8,seed=3,gamma=0.99"; }
serial() {  # serial VI: seconds per sweep of the OpenMP kernel, one thread
  OMP_NUM_THREADS=1 "$mdplab" solve --problem "$(model "$1")" --epsilon 1e-3 --format json |
    python3 -c 'import json,sys; j=json.load(sys.stdin); print(j["seconds"]/j["iterations"])'
}
summary='
import json, sys
j = json.load(sys.stdin)
d = j["distributed"]
sweep = d["seconds_in_bellman"] / max(1, d["bellman_sweeps"])
ksp = d["seconds_in_ksp"] / d["ksp_iterations"] if d["ksp_iterations"] else float("nan")
fields = [f"{sweep:.4g}", f"{ksp:.4g}", max(d["block_bytes_per_rank"]), sum(d["halo_per_rank"]),
          sum(d["nonzeros_per_rank"]), max(d["peak_rss_bytes_per_rank"]),
          max(d["nonzeros_per_rank"]), j["iterations"], d["ksp_iterations"]]
print(" ".join(str(f) for f in fields))
'
petsc() {  # RANKS STATES METHOD
  mpiexec -np "$1" --oversubscribe -x OMP_NUM_THREADS=1 "$mdplab" solve --backend petsc \
    --problem "$(model "$2")" --method "$3" --epsilon 1e-3 --format json | python3 -c "$summary"
}
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
base=$(serial "$states")
echo "serial  1 $states  sweep ${base}s"
for ranks in 1 2; do
  read -r sweep ksp bytes halo nnz rss maxnnz outer kits < <(petsc "$ranks" "$states" pi)
  echo "strong  $ranks $states nnz=$nnz max_nnz_rank=$maxnnz sweep=${sweep}s ksp_it=${ksp}s max_block=${bytes}B peak_rss=${rss}B halo=$halo pi_outer=$outer ksp_its=$kits sweep/serial=$(python3 -c "print(f'{$sweep/$base:.3f}')")"
done
for ranks in 1 2; do
  n=$((states * ranks / 2))
  read -r sweep ksp bytes halo nnz rss maxnnz outer kits < <(petsc "$ranks" "$n" pi)
  echo "weak    $ranks $n nnz=$nnz max_nnz_rank=$maxnnz sweep=${sweep}s ksp_it=${ksp}s max_block=${bytes}B peak_rss=${rss}B halo=$halo pi_outer=$outer ksp_its=$kits"
done
