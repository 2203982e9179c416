#!/usr/bin/env bash
# Runs the flexlink CLI on every tests/bad_inputs/*.yaml and checks that it fails cleanly: a
# non-zero exit (the one given by "# exit:" if any), nothing on stdout, exactly one line on stderr
# that contains the "# expect:" fragment and starts with the place the error comes from
# ("# where:" file = file:line:col, file-only = the file name, set = the --set override, none).
# "# command:" (default validate) and "# args:" ({self} = this file, {tmp} = a fresh directory)
# set the command line. A failing run must leave no output file behind.
#   tests/bad_inputs/check.sh build/flexlink
set -uo pipefail
bin=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
scenes=("$here"/*.yaml)
shopt -s nullglob
set -f  # arguments such as --set time.steps=[1 are literal
passed=0 failed=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for scene in "${scenes[@]}"; do
  name=$(basename "$scene")
  expect="" where=file command=validate args="" want_exit=""
  while IFS= read -r line; do
    case "$line" in
      "# expect: "*) expect=${line#"# expect: "} ;;
      "# where: "*) where=${line#"# where: "} ;;
      "# command: "*) command=${line#"# command: "} ;;
      "# args: "*) args=${line#"# args: "} ;;
      "# exit: "*) want_exit=${line#"# exit: "} ;;
      "#"*) ;;
      *) break ;;
    esac
  done <"$scene"
  tmp="$work/${name%.yaml}"
  mkdir "$tmp"
  args=${args//\{self\}/$scene}; args=${args//\{tmp\}/$tmp}
  # shellcheck disable=SC2086
  # A case that never ends (an endless loop deaf to SIGTERM) is killed after 120 s and fails.
  (cd "$tmp" && timeout -s KILL 120 "$bin" "$command" "$scene" $args >"$tmp/stdout" 2>"$tmp/stderr")
  code=$?
  mapfile -t err_lines <"$tmp/stderr"
  err=${err_lines[0]:-}
  problems=()
  [ -n "$expect" ] || problems+=("no '# expect:' line")
  [ "$code" -ne 0 ] || problems+=("exit code 0")
  [ -z "$want_exit" ] || [ "$code" -eq "$want_exit" ] || problems+=("exit code $code, expected $want_exit")
  [ "$code" -lt 128 ] || [ "$code" -eq 130 ] || problems+=("killed by a signal (exit $code)")
  [ ! -s "$tmp/stdout" ] || problems+=("wrote to stdout")
  [ ${#err_lines[@]} -eq 1 ] || problems+=("stderr is not exactly one line")
  [[ "$err" == *"$expect"* ]] || problems+=("message lacks the fragment")
  case "$where" in
    file) [[ "$err" =~ ^flexlink:\ "$scene":[0-9]+:[0-9]+:\  ]] || problems+=("no file:line:col prefix") ;;
    file-only) [[ "$err" == "flexlink: $scene: "* ]] || problems+=("no file prefix") ;;
    set) [[ "$err" == "flexlink: --set "* ]] || problems+=("no --set prefix") ;;
    none) ;;
    *) problems+=("unknown where: $where") ;;
  esac
  set +f; left=("$tmp"/out/* "$tmp"/out/.[!.]*); set -f
  [ ${#left[@]} -eq 0 ] || problems+=("left files in the output directory: ${left[*]}")
  if [ ${#problems[@]} -eq 0 ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    printf 'FAIL %s: %s\n  expected: %s\n  got (exit %s): %s\n' "$name" "$(IFS=';'; echo "${problems[*]}")" \
      "$expect" "$code" "$err"
  fi
done
echo "bad_inputs: $passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -ge 40 ]
