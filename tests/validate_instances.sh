#!/usr/bin/env bash
# tests/validate_instances.sh LOOKOUT PROJECT_DIR
# Solves every forest of bench/instances with `lookout solve` (default memetic, plus
# exact where it fits, msga and the paper's rivals) and of bench/fleet, and checks each
# plan with the independent validator in tests/tools/validate_solution.py.
set -uo pipefail
lookout=$1
project=$2
validator=$project/tests/tools/validate_solution.py
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
failures=0
check() {  # forest algorithm [extra solve args]
    local forest=$1 algorithm=$2 name
    shift 2
    name=$(basename "$forest" .json)
    if ! "$lookout" solve "$forest" --algorithm "$algorithm" "$@" >"$out/$name.$algorithm.json"; then
        echo "FAIL $name $algorithm: lookout solve failed"
        failures=$((failures + 1))
    elif ! line=$(python3 "$validator" "$forest" "$out/$name.$algorithm.json"); then
        echo "FAIL $name $algorithm: $line"
        failures=$((failures + 1))
    else
        echo "$name $algorithm: $line"
    fi
}
for forest in "$project"/bench/instances/*.json; do
    case "$(basename "$forest")" in
        scale*) check "$forest" memetic --time-limit 2 ;;
        *) check "$forest" memetic ;;
    esac
    case "$(basename "$forest")" in
        case1-*) check "$forest" exact ;;
    esac
    case "$(basename "$forest")" in
        scale1000*) ;;
        *) check "$forest" msga --generations 200 ;;
    esac
    # The rivals of the paper's comparison (Sec. 4.3), at a small budget on the forests
    # of its size; the scale forests are left to the algorithms meant for them.
    case "$(basename "$forest")" in
        scale*) ;;
        *) for rival in p-alns iga hgwode imo-ga; do check "$forest" "$rival" --generations 100; done ;;
    esac
done
# The fleet forests (several bases and UAVs, round windows, no-fly zones): memetic plans
# every one, exact proves the small single-UAV ones around their zones.
for forest in "$project"/bench/fleet/*.json; do
    case "$(basename "$forest")" in
        best_known.json) continue ;;
        fleet-*) check "$forest" memetic --time-limit 3 ;;
        *) check "$forest" memetic ;;
    esac
    case "$(basename "$forest")" in
        nofly-case1-*) check "$forest" exact ;;
    esac
done
echo "$failures failure(s)"
[ "$failures" -eq 0 ]
