#!/usr/bin/env bash
# Runs the performance suite and its baselines in one run (the same minutes, the same machine) and
# writes a JSON report with the ratios docs/performance.md quotes, plus the same as a Markdown
# table. Figures in the docs come from such a report, named by its date and machine.
#   bash bench/run.sh                       # everything, 5 repetitions, into bench-report/
#   bash bench/run.sh -o DIR --reps 3       # another folder, fewer repetitions
#   bash bench/run.sh --quick               # 1 repetition, the renderers only (a smoke run)
# Needs a Release build with the benchmarks (scripts/build.sh builds them by default).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

out=bench-report reps=5 quick=0
while (($#)); do
  case $1 in
    -o) out=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --quick) quick=1 reps=1; shift ;;
    -h|--help) sed -n 2,8p "$0"; exit 0 ;;
    *) echo "bench/run.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ $reps =~ ^[1-9][0-9]*$ ]] || { echo "bench/run.sh: --reps: expected a positive integer, got '$reps'" >&2; exit 2; }
for b in build/bench/drlf_bench build/bench/drlf_analysis_bench; do
  [[ -x $b ]] || { echo "bench/run.sh: $b is missing: build first (bash scripts/build.sh)" >&2; exit 1; }
done
mkdir -p "$out"
common=(--benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true
        --benchmark_format=console)
# The renderers against the OpenCV shift-and-sum baseline and the memory-read limit.
filter='BM_MemoryRead|BM_OpenCvShiftSum|BM_Coherent/|BM_RayTrace/5'
build/bench/drlf_bench "${common[@]}" --benchmark_filter="$filter" \
  --benchmark_out="$out/render.json" --benchmark_out_format=json
if ((quick == 0)); then
  # The plane sweep of depth from focus and multi-focal sets (issue 17's targets).
  build/bench/drlf_analysis_bench "${common[@]}" \
    --benchmark_filter='BM_Depth80Planes/0|BM_DepthSweep80Planes|BM_MultiFocalSet/0/' \
    --benchmark_out="$out/analysis.json" --benchmark_out_format=json
fi
python3 bench/report.py "$out" --commit "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
