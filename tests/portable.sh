#!/usr/bin/env bash
# The data check (python -m tactstiff check-data) under other code paths of this machine, one
# at a time and then all together: one numba thread; numpy without its AVX-512 kernels (AVX2
# and FMA3 only, as on a processor without AVX-512); numba compiled for a generic x86-64; no
# derivation cache (every sympy derivation afresh). `make test-portable` runs it.
set -uo pipefail
PY=${PY:-.venv/bin/python}
settings=(
  "NUMBA_NUM_THREADS=1"
  "NPY_DISABLE_CPU_FEATURES=X86_V4 AVX512_ICL"
  "NUMBA_CPU_NAME=generic"
  "TACTSTIFF_CACHE=off"
)
status=0
run() {
  local log
  log=$(mktemp)
  if env "$@" "$PY" -m tactstiff check-data --quiet >"$log" 2>&1; then
    echo "ok    $*: $(tail -1 "$log")"
  else
    echo "FAILS $*:"
    grep -v '^ok ' "$log"
    status=1
  fi
  rm -f "$log"
}
for s in "${settings[@]}"; do
  run "$s"
done
run "${settings[@]}"
exit $status
