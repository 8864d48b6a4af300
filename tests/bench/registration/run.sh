#!/usr/bin/env bash
# The registration benchmark of issue 4, one command from nothing:
#   tests/bench/registration/run.sh [tg-bench-registration options, e.g. --sim-frames 300]
# Configures and builds tg-bench-registration (Release, -j2) in $TG_BENCH_BUILD (default build/bench),
# creates a Python venv there with the PyPI peers (small-gicp, kiss-icp; pinned below), runs this
# project's method and PCL NDT (C++), then small_gicp and KISS-ICP (Python) on the very same inputs,
# all on one thread, and prints the table (also written to <build>/bench-registration/table.md).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../../.." && pwd)
build=${TG_BENCH_BUILD:-$root/build/bench}
out=$build/bench-registration
venv=$build/bench-venv

if [[ ! -f $build/build.ninja ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
ninja -C "$build" -j2 tg-bench-registration

if ! "$venv/bin/python" -c "import small_gicp, kiss_icp, numpy" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet "small-gicp==1.0.1" "kiss-icp==1.3.0" "numpy<3"
fi

# One thread for everyone: OpenMP/TBB/BLAS pools of the peers included.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 TBB_NUM_THREADS=1
"$build/bin/tg-bench-registration" --out "$out" "$@"
"$venv/bin/python" "$here/peers.py" "$out"
"$venv/bin/python" "$here/report.py" "$out" | tee "$out/table.md"
