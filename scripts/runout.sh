# Helpers for the benchmark scripts that compare two variants of a run (sourced, not run):
#   median               the median of the numbers on standard input, one a line;
#   runout_row LABEL OUT RATE...
#                        one Markdown row: LABEL, the backend, particles and steps of OUT/Run.out
#                        and the rates given;
#   runout_rate OUT      the particle-steps per second of the steps alone in OUT/Run.out.
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
runout_rate() { sed -nE 's/.*the steps alone: ([0-9.e+]+) particle-steps per second.*/\1/p' "$1/Run.out" | tail -1; }
runout_row() {
  local label=$1 out=$2
  shift 2
  local steps parts backend
  steps=$(sed -nE 's/^Steps: ([0-9]+) .*/\1/p' "$out/Run.out" | tail -1)
  parts=$(sed -nE 's/^Particles: ([0-9,]+).*/\1/p' "$out/Run.out" | head -1)
  backend=$(sed -nE 's/^Backend: ([^,(]*).*/\1/p' "$out/Run.out" | head -1)
  echo "| $label | ${backend% } | $parts | $steps | $* |"
}
