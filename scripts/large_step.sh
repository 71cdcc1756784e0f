#!/bin/sh
# large_step.sh - the large-step scheme's settings (docs/method.md section 1.6), one definition
# for `make bench`, `make study SCHEME=large` and tests/test_large_step.sh.
#   large_step.sh pre        the preprocessor's --set flags (model keys)
#   large_step.sh run L0     the solver's --set flags for spacing L0 (m): the adaptive step,
#                            dt_max = 0.2 l0 sqrt(rho / (rho g H)) at the tanks' still depth
#                            H = 0.093 m (the spring limit, about 0.21 l0 s/m), at most 2e-3 s
#   large_step.sh run L0 coupled   the same for a scene with elastic walls, dt_max at most 1e-3 s:
#                            the staggered coupling lags the wall by one step, and at 2e-3 s the
#                            walls' vibration grows (docs/results.md, "Large steps with elastic walls")
case ${1-} in
pre) echo "--set mps.gamma_time=0.005 --set mps.shifting=0.02 --set mps.collision_distance_wall=0.9 --set mps.surface_dense=1 --set mps.collision_wall_all=yes" ;;
run)
    [ -n "${2-}" ] || { echo "large_step.sh: run needs the spacing L0 (m)" >&2; exit 2; }
    cap=2e-3; [ "${3-}" = coupled ] && cap=1e-3
    dt=$(awk -v l="$2" -v c="$cap" 'BEGIN { d = 0.2 * l * sqrt(1 / (9.81 * 0.093)); printf "%.2g", d < c ? d : c }')
    echo "--set time.adaptive=yes --set time.cfl=0.2 --set time.cfl_accel=0 --set time.cfl_pressure=0.3 --set time.dt_max=$dt" ;;
*) echo "usage: large_step.sh pre | run L0 [coupled]" >&2; exit 2 ;;
esac
