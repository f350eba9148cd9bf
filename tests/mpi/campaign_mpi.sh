#!/usr/bin/env bash
# A distributed campaign (docs/campaigns.md "Distributed campaigns") under a real Open MPI job:
#   campaign_mpi.sh UVTRACK_CLI SOURCE_DIR OUT_DIR MPIEXEC
# 1. campaigns/quick_robustness.yaml run by one process and by `mpiexec -n 2 --oversubscribe`:
#    the databases hold the same rows (every column but the wall time and the session; every
#    deterministic metric bit for bit; every varied value), and the other rank simulated some runs.
# 2. A bad campaign file under mpiexec: exit 2, the located message printed once, nothing written.
# 3. campaigns/monte_carlo_400.yaml under mpiexec, both ranks killed with SIGKILL once some runs are
#    stored, then the same command again: it resumes, and the final database has every run exactly
#    once and equals the single-process run of the same campaign.
# 4. The same campaign under mpiexec with SIGTERM sent to rank 1 alone mid-way: rank 0 stops the
#    campaign as interrupted (exit 143, names rank 1 and the signal, session `interrupted`), and the
#    same command resumes to the single-process rows.
set -uo pipefail
CLI=$1
SRC=$2
OUT=$3
MPIEXEC=$4
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# Open MPI refuses to start as root unless told; CI containers run as root.
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
MPI=("$MPIEXEC" -n 2 --oversubscribe)
rm -rf "$OUT"
mkdir -p "$OUT"
cd "$SRC" || exit 1

# Compares two campaign databases; prints what differs and exits non-zero.
compare_db() {
  python3 - "$1" "$2" <<'EOF'
import sqlite3, sys
def dump(path):
    c = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    cols = [r[1] for r in c.execute("PRAGMA table_info(runs)")]
    keep = [x for x in cols if x not in ("wall_s", "session_id")]
    runs = c.execute(f"SELECT {','.join(keep)} FROM runs ORDER BY run_index").fetchall()
    distinct = c.execute("SELECT count(DISTINCT run_index) FROM runs").fetchone()[0]
    metrics = c.execute("SELECT m.run_index, m.name, quote(m.value) FROM metrics m JOIN metric_info i "
                        "ON i.name = m.name WHERE i.deterministic = 1 ORDER BY 1, 2").fetchall()
    values = c.execute("SELECT run_index, position, quote(value) FROM run_values ORDER BY 1, 2").fetchall()
    total = c.execute("SELECT total_runs FROM campaign").fetchone()[0]
    return keep, runs, distinct, metrics, values, total
a, b = dump(sys.argv[1]), dump(sys.argv[2])
bad = []
if a[0] != b[0]: bad.append(f"columns {a[0]} vs {b[0]}")
if len(b[1]) != b[5] or b[2] != b[5]: bad.append(f"{len(b[1])} rows, {b[2]} distinct runs for {b[5]} runs")
if a[1] != b[1]: bad.append(f"run rows differ ({sum(x != y for x, y in zip(a[1], b[1]))} of {len(a[1])})")
if not a[3] or a[3] != b[3]: bad.append(f"deterministic metrics differ ({len(a[3])} vs {len(b[3])} values)")
if a[4] != b[4]: bad.append("varied values differ")
print(f"{len(b[1])} runs, {len(b[3])} metric values, {len(b[4])} varied values compared")
for x in bad: print("  differs: " + x)
sys.exit(1 if bad else 0)
EOF
}

# ---- 1. one process vs two ----
"$CLI" campaign campaigns/quick_robustness.yaml --out "$OUT/single" --no-plots -q > /dev/null 2> "$OUT/single.err" \
  || fail "single-process campaign: exit $? ($(tail -2 "$OUT/single.err"))"
"${MPI[@]}" "$CLI" campaign campaigns/quick_robustness.yaml --out "$OUT/mpi" --no-plots > "$OUT/mpi.out" 2> "$OUT/mpi.err" \
  || fail "mpiexec campaign: exit $? ($(tail -5 "$OUT/mpi.err"))"
grep -q "MPI: 2 processes" "$OUT/mpi.err" || fail "mpiexec run does not say it runs as 2 processes"
other=$(sed -n 's/.* \([0-9][0-9]*\) by the other processes.*/\1/p' "$OUT/mpi.err")
if [ -z "$other" ] || [ "$other" -eq 0 ]; then fail "rank 1 simulated no run (stderr: $(grep 'other processes' "$OUT/mpi.err"))"; fi
compare_db "$OUT/single/campaign.sqlite" "$OUT/mpi/campaign.sqlite" || fail "single-process and MPI databases differ"
[ -f "$OUT/mpi/summary.md" ] && [ -f "$OUT/mpi/report.html" ] || fail "MPI run wrote no summary.md / report.html"

# ---- 2. a bad campaign, reported once ----
cat > "$OUT/bad.yaml" <<EOF
name: bad
scenario: $SRC/scenarios/default.yaml
seeds: 2
bogus: 1
EOF
"${MPI[@]}" "$CLI" campaign "$OUT/bad.yaml" --out "$OUT/bad_out" > /dev/null 2> "$OUT/bad.err"
rc=$?
[ "$rc" -eq 2 ] || fail "bad campaign under mpiexec: exit $rc, expected 2"
n=$(grep -c "bad.yaml:4:1: bogus: unknown key" "$OUT/bad.err")
[ "$n" -eq 1 ] || fail "bad campaign: the located message is printed $n times, expected once ($(head -3 "$OUT/bad.err"))"
[ ! -e "$OUT/bad_out" ] || fail "bad campaign: $OUT/bad_out was created"

# Polls a campaign database (up to 30 s) until it holds at least N runs; prints the count reached.
wait_for_stored() {
  local n=0
  for _ in $(seq 1 600); do
    sleep 0.05
    n=$(python3 -c "import sqlite3; print(sqlite3.connect('file:$1?mode=ro', uri=True).execute('SELECT count(*) FROM runs').fetchone()[0])" 2> /dev/null || echo 0)
    [ "$n" -ge "$2" ] && break
  done
  echo "$n"
}

# ---- 3. SIGKILL mid-way, resumed ----
"$CLI" campaign campaigns/monte_carlo_400.yaml --out "$OUT/mc_single" --no-plots -q > /dev/null 2> "$OUT/mc_single.err" \
  || fail "single-process monte_carlo_400: exit $?"
"${MPI[@]}" "$CLI" campaign campaigns/monte_carlo_400.yaml --out "$OUT/mc_mpi" --no-plots -q > /dev/null 2>&1 &
launcher=$!
stored=$(wait_for_stored "$OUT/mc_mpi/campaign.sqlite" 30)
ranks=$(pgrep -P "$launcher")
# shellcheck disable=SC2086
[ -n "$ranks" ] && kill -9 $ranks
wait "$launcher" 2> /dev/null
echo "killed the ranks ($(echo $ranks)) with $stored runs stored"
if [ "$stored" -lt 30 ] || [ "$stored" -ge 400 ]; then fail "could not kill the MPI campaign mid-way ($stored runs stored)"; fi
"${MPI[@]}" "$CLI" campaign campaigns/monte_carlo_400.yaml --out "$OUT/mc_mpi" --no-plots > "$OUT/mc_resume.out" 2> "$OUT/mc_resume.err" \
  || fail "resumed MPI campaign: exit $? ($(tail -5 "$OUT/mc_resume.err"))"
before=$(sed -n 's/.* this session, \([0-9][0-9]*\) already stored.*/\1/p' "$OUT/mc_resume.out")
if [ -z "$before" ] || [ "$before" -lt "$stored" ] || [ "$before" -ge 400 ]; then
  fail "the second run did not resume: '$(tail -1 "$OUT/mc_resume.out")'"
fi
compare_db "$OUT/mc_single/campaign.sqlite" "$OUT/mc_mpi/campaign.sqlite" || fail "resumed MPI database differs from the single-process one"

# ---- 4. SIGTERM to the worker rank alone ----
# Which child of mpiexec is rank 1: Open MPI puts the rank in each process's environment.
rank_pid() {
  for p in $(pgrep -P "$1"); do
    if tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2"; then echo "$p"; fi
  done
}
"${MPI[@]}" "$CLI" campaign campaigns/monte_carlo_400.yaml --out "$OUT/mc_term" --no-plots -q > /dev/null 2> "$OUT/mc_term.err" &
launcher=$!
stored=$(wait_for_stored "$OUT/mc_term/campaign.sqlite" 30)
worker=$(rank_pid "$launcher" 1)
[ -n "$worker" ] && kill -TERM "$worker"
wait "$launcher"
rc=$?
echo "sent SIGTERM to rank 1 (pid $worker) with $stored runs stored; mpiexec exit $rc"
if [ -z "$worker" ] || [ "$stored" -lt 30 ] || [ "$stored" -ge 400 ]; then
  fail "could not signal rank 1 mid-way (pid '$worker', $stored runs stored)"
else
  [ "$rc" -ne 0 ] || fail "SIGTERM to rank 1: mpiexec exit 0"
  grep -q "rank 1 was stopped by signal 15 (SIGTERM): stopping the campaign" "$OUT/mc_term.err" \
    || fail "SIGTERM to rank 1: rank 0 does not say so ($(head -3 "$OUT/mc_term.err"))"
  grep -q "interrupted by signal 15 (SIGTERM): stopped with [0-9]* of 400 runs" "$OUT/mc_term.err" \
    || fail "SIGTERM to rank 1: no interruption summary ($(tail -3 "$OUT/mc_term.err"))"
  grep -q "Exit code: *143" "$OUT/mc_term.err" \
    || fail "SIGTERM to rank 1: no rank exited 143 ($(grep -i 'exit code' "$OUT/mc_term.err"))"
  status=$(python3 -c "import sqlite3; print(sqlite3.connect('file:$OUT/mc_term/campaign.sqlite?mode=ro', uri=True).execute('SELECT outcome FROM sessions ORDER BY id DESC').fetchone()[0])")
  [ "$status" = interrupted ] || fail "SIGTERM to rank 1: the session is '$status', expected 'interrupted'"
fi
"${MPI[@]}" "$CLI" campaign campaigns/monte_carlo_400.yaml --out "$OUT/mc_term" --no-plots > "$OUT/mc_term_resume.out" 2> "$OUT/mc_term_resume.err" \
  || fail "MPI campaign resumed after SIGTERM to rank 1: exit $? ($(tail -5 "$OUT/mc_term_resume.err"))"
compare_db "$OUT/mc_single/campaign.sqlite" "$OUT/mc_term/campaign.sqlite" || fail "database resumed after SIGTERM to rank 1 differs from the single-process one"

if [ "$failures" -gt 0 ]; then
  echo "$failures check(s) failed; outputs in $OUT" >&2
  exit 1
fi
echo "distributed campaign: same rows as one process, bad input reported once, resume after SIGKILL, SIGTERM to one rank interrupts: ok"
