#!/usr/bin/env bash
# The benchmarks of docs/benchmarks.md, as commands. Usage: benchmarks/run.sh SECTION...
# Sections: planner (issue 2), macros (issue 4), study (issue 6), all. About 3 hours for all;
# scale (issue 16, not in all): the default configuration against the plain procedure on a small
# subset, about 15 minutes (SCALE=full: the default one on the whole layout, hours; SCALE=sample:
# first the first object of each class from 8 links on, into the same store; SCALE=configs: the
# subset of the goal, two objects per class from 8 links on at 120 s, for each configuration:
# SAES best, in stages, MAES, satisficing, plain; SCALE=simple: the simple model, 4-20 links at
# 4, 6, 8, 12 angles, 2 objects a class, 300 s, the default configuration). Results go to
# benchmarks/results/SECTION.sqlite (an interrupted run resumes); reports to
# benchmarks/results/SECTION-*.md and cactus plots next to them.
# satisficing (issue 16, not in all): `macrogen plan --satisficing` at 10 s on one object per class
# of 6, 8, 10, 12 links at 4, 6, 8, 12 angles, each plan against the domain's exact optimum and
# lower bound (benchmarks/results/satisficing-10s-lengths.md), with and without the search
# guidance; a few minutes (TIMEOUT_SAT=30: the same at 30 s).
# fd (issue 15, not in all, needs the extra .[fd]): clingo against Fast Downward on 6
# objects, benchmarks/results/fd.tsv.
set -euo pipefail
cd "$(dirname "$0")/.."
M=${MACROGEN:-.venv/bin/macrogen}
JOBS=${JOBS:-2}
TIMEOUT=${TIMEOUT:-60}
MEM=${MEM:-8192}            # MB per run (2 runs at a time on 24 GB)
INST=benchmarks/instances
OUT=benchmarks/results
mkdir -p "$INST" "$OUT"
B=encodings/base
G=encodings/generated

bench() {  # bench DB MODE "PLAN ARGS" ENCODINGS INSTANCES
  "$M" bench --db "$1" --mode "$2" --plan-args="$3" --encodings "$4" --instances "$5" \
    --timeout "$TIMEOUT" --memory-limit "$MEM" --jobs "$JOBS" --no-progress
}

lengths() {  # lengths DB OUT: every stored plan against the domain's exact optimum and lower bound
  .venv/bin/python - "$1" > "$2" <<'PY'
import json, os, sys
from macrogen.bench.store import Store
from macrogen.domains import find_plugin

def here(path):
    """The instance in this checkout (a store made in another worktree keeps its paths)."""
    i = path.find("benchmarks/instances/")
    return path if os.path.exists(path) or i < 0 else path[i:]

def simple(r):
    """The plan's length in simple actions (a macro step counts the actions it expands to)."""
    if r.plan is None:
        return r.length
    return sum(len(s["expands_to"]) if s.get("expands_to") else 1 for s in json.loads(r.plan))

print("| configuration | class | status | time (s) | steps | simple actions | lower bound | optimum | gap to bound | over optimum | called optimal |")
print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|")
with Store.create_or_open(sys.argv[1]) as store:
    rows = sorted(store.records(), key=lambda r: (r.encoding, r.links or 0, r.angles or 0))
    for r in rows:
        path = here(r.instance_path)
        plugin = find_plugin(path)
        opt, lb = plugin.optimum(path), plugin.lower_bound(path, 1, None)
        if r.length is not None:  # a plan, even one that came past the time limit
            actions = simple(r)
            gap, over = f"{100 * (actions - lb) / lb:.1f}%", f"{100 * (actions - opt) / opt:.1f}%"
            assert actions >= opt, "a plan shorter than the exact optimum"
            length = r.length
        else:
            gap = over = length = actions = "-"
        print(f"| {r.encoding} | {r.family} | {r.status} | {r.wall_s:.1f} | {length} | {actions} | {lb} | {opt} | {gap} | {over} | {r.optimal} |")
PY
}

planner() {
  local db=$OUT/planner.sqlite
  "$M" generate --model extended --links 4,5,6,8 --angles 4 --per-class 10 --seed 2026 --out $INST/planner-ext
  "$M" generate --model extended --links 4 --angles 6 --per-class 10 --seed 2026 --out $INST/planner-ext
  "$M" generate --model simple --links 12 --angles 4,6 --per-class 10 --seed 2026 --out $INST/planner-std
  local best=$B/saes.lp+$B/saes_symmetry.lp+$B/saes_bound.lp
  # the published procedure, incremental solving, and the best combination, side by side
  bench $db restart "--plain" "saes-restart=$B/saes.lp" $INST/planner-ext
  bench $db incremental "--plain" "saes-incremental=$B/saes.lp" $INST/planner-ext
  bench $db incremental "--start-horizon auto" "saes-best=$best" $INST/planner-ext
  bench $db incremental "--satisficing --no-race --start-horizon auto --knowledge none" "saes-satisficing=$B/saes.lp" $INST/planner-ext
  bench $db incremental "--satisficing --no-race --start-horizon auto" "saes-satisficing-best=$best" $INST/planner-ext
  # each lever alone (and all together with two threads), on 5 and 6 links at 4 angles
  mkdir -p $INST/planner-levers
  cp -r $INST/planner-ext/5_4 $INST/planner-ext/6_4 $INST/planner-levers/
  bench $db incremental "--start-horizon auto --knowledge none" "lever-lower-bound=$B/saes.lp" $INST/planner-levers
  bench $db incremental "--plain" "lever-symmetry=$B/saes.lp+$B/saes_symmetry.lp" $INST/planner-levers
  bench $db incremental "--plain" "lever-bound-constraints=$B/saes.lp+$B/saes_bound.lp" $INST/planner-levers
  bench $db incremental "--start-horizon auto --threads 2 --config many" "lever-all-2-threads=$best" $INST/planner-levers
  # Standard on 12 links
  bench $db restart "--plain" "standard-restart=$B/standard.lp" $INST/planner-std
  bench $db incremental "--plain" "standard-incremental=$B/standard.lp" $INST/planner-std
  bench $db incremental "--start-horizon auto" "standard-best=$B/standard.lp+$B/standard_bound.lp" $INST/planner-std
  "$M" report --db $db --format markdown --output $OUT/planner-report.md --plot $OUT/planner-cactus.png --log-y
}

macros() {
  local db=$OUT/macros.sqlite
  "$M" generate --model extended --links 4,5,6,7,8 --angles 4,6 --per-class 5 --seed 2027 --out $INST/macros-ext
  # plain encodings, incremental planner from horizon 0
  bench $db incremental "--plain" "saes=$B/saes.lp" $INST/macros-ext
  bench $db incremental "--plain" "maes=$G/maes.lp" $INST/macros-ext
  bench $db incremental "--plain" "maes-only=$G/maes_only.lp" $INST/macros-ext
  # with the planner's knowledge: symmetry breaking, bound on the steps left, lower-bound start
  bench $db incremental "--start-horizon auto" "saes-best=$B/saes.lp+$B/saes_symmetry.lp+$B/saes_bound.lp" $INST/macros-ext
  bench $db incremental "--start-horizon auto --const setup=1" "maes-best=$G/maes_symmetry.lp+$B/saes_bound.lp" $INST/macros-ext
  bench $db incremental "--start-horizon auto --const setup=1" "maes-only-best=$G/maes_only.lp+$B/saes_bound.lp" $INST/macros-ext
  # the bound alone with the macros (no symmetry breaking): optimal in macro steps of maes.lp
  bench $db incremental "--start-horizon auto --const setup=1" "maes-bound=$G/maes.lp+$B/saes_bound.lp" $INST/macros-ext
  "$M" report --db $db --format markdown --output $OUT/macros-report.md --plot $OUT/macros-cactus.png --log-y
  "$M" report --db $db --scatter saes,maes --plot $OUT/macros-scatter.png > /dev/null
  "$M" report --db $db --scatter saes-best,maes-bound --plot $OUT/macros-scatter-best.png > /dev/null
}

study() {
  local db=$OUT/study.sqlite
  "$M" generate --model extended --links 4,5,6,7,8,10,11,12 --angles 4,6 --per-class 2 --seed 2028 --out $INST/study-ext
  "$M" generate --model simple --links 4,5,6,7,8,10,11,12 --angles 4,6 --per-class 2 --seed 2028 --out $INST/study-std
  # the study's procedure (restart from horizon 0) on the shipped encodings
  bench $db restart "--plain" "Standard=$B/standard.lp" $INST/study-std
  bench $db restart "--plain" "SAES=$B/saes.lp,MAES=$G/maes.lp,MAES-only=$G/maes_only.lp" $INST/study-ext
  # and this project's planner with its knowledge files (docs/domain.md, "Planner knowledge")
  bench $db incremental "--start-horizon auto" "Standard-best=$B/standard.lp+$B/standard_bound.lp" $INST/study-std
  bench $db incremental "--start-horizon auto" "SAES-best=$B/saes.lp+$B/saes_symmetry.lp+$B/saes_bound.lp" $INST/study-ext
  bench $db incremental "--start-horizon auto --const setup=1" "MAES-best=$G/maes_symmetry.lp+$B/saes_bound.lp" $INST/study-ext
  "$M" report --db $db --format markdown --output $OUT/study-report.md --plot $OUT/study-cactus.png --log-y
}

scale() {
  # `macrogen plan` with no flags (the domain's lower bound as start, the shipped model's
  # knowledge files added) against the study's plain procedure (restart from horizon 0)
  # SAES-default-compact: the default since saes.lp is solved as saes_compact.lp; the stores'
  # SAES-default rows were made by the default before it (saes.lp solved as written)
  local db=$OUT/scale.sqlite
  if [ "${SCALE:-subset}" = full ] || [ "${SCALE:-subset}" = sample ]; then
    # the goal's layout: 4-15 links at 4, 6, 8 and 12 angles, 5 objects per class, 300 s;
    # the default since stop 22 races the search against the stages (two processes a run:
    # one at a time); the store's SAES-default rows are an earlier default (saes.lp as
    # written, the search alone)
    db=$OUT/scale-full.sqlite
    "$M" generate --model extended --links 4,5,6,7,8,9,10,11,12,13,14,15 --angles 4,6,8,12 --per-class 5 --seed 2029 --out $INST/scale-full-ext
    if [ "$SCALE" = sample ]; then
      # first object of every class from 8 links on, into the same store (a run is keyed
      # by the instance's name and content, so SCALE=full later runs only the others)
      for d in $INST/scale-full-ext/*/; do
        c=$(basename "$d")
        if [ "${c%_*}" -ge 8 ]; then
          mkdir -p "$INST/scale-full-sample/$c"
          ln -sf "../../scale-full-ext/$c/instance_01.lp" "$INST/scale-full-sample/$c/instance_01.lp"
        fi
      done
      JOBS=1 TIMEOUT=300 bench $db incremental "" "SAES-default-raced=$B/saes.lp" $INST/scale-full-sample
    else
      JOBS=1 TIMEOUT=300 bench $db incremental "" "SAES-default-raced=$B/saes.lp" $INST/scale-full-ext
    fi
    "$M" report --db $db --format markdown --output $OUT/scale-full-report.md --plot $OUT/scale-full-cactus.png --log-y
    return
  fi
  if [ "${SCALE:-subset}" = simple ]; then
    # the goal's simple model: every class to 20 links at every granularity, the default
    # configuration (standard.lp recognised: its bound), 2 objects a class, 300 s
    db=$OUT/scale-simple.sqlite
    "$M" generate --model simple --links $(seq -s, 4 20) --angles 4,6,8,12 --per-class 2 --seed 2031 --out $INST/scale-simple
    # the default races the search against the stages (two processes a run: one at a time);
    # the search alone (--no-race) is the default before the race
    JOBS=1 TIMEOUT=300 bench $db incremental "" "Standard-default=$B/standard.lp" $INST/scale-simple
    TIMEOUT=300 bench $db incremental "--no-race" "Standard-search=$B/standard.lp" $INST/scale-simple
    "$M" report --db $db --format markdown --output $OUT/scale-simple-report.md --plot $OUT/scale-simple-cactus.png --log-y
    lengths $db $OUT/scale-simple-lengths.md
    return
  fi
  if [ "${SCALE:-subset}" = configs ]; then
    # the goal's subset: two objects per class of the full layout from 8 links on (LINKS
    # narrows it, e.g. LINKS="8 9"), 120 s, each configuration in turn over all of them
    db=$OUT/scale-configs.sqlite
    "$M" generate --model extended --links 4,5,6,7,8,9,10,11,12,13,14,15 --angles 4,6,8,12 --per-class 5 --seed 2029 --out $INST/scale-full-ext
    local sub=$INST/scale-configs
    rm -rf "$sub"
    for l in ${LINKS:-8 9 10 11 12 13 14 15}; do
      for a in 4 6 8 12; do
        mkdir -p "$sub/${l}_$a"
        for k in 01 02; do
          ln -sf "../../scale-full-ext/${l}_$a/instance_$k.lp" "$sub/${l}_$a/instance_$k.lp"
        done
      done
    done
    local bound="--start-horizon auto --const setup=1"
    TIMEOUT=120 bench $db incremental "" "SAES-best=$B/saes.lp" $sub
    # the same model written to ground less (saes_compact.lp), with the same knowledge files
    TIMEOUT=120 bench $db incremental "" "SAES-compact=$B/saes_compact.lp" $sub
    TIMEOUT=120 bench $db incremental "--stages 2" "SAES-stages-2=$B/saes.lp" $sub
    TIMEOUT=120 bench $db incremental "$bound" "MAES-only-best=$G/maes_only.lp+$B/saes_bound.lp" $sub
    # the search alone (--satisficing before it raced the stages: the store's rows of then)
    TIMEOUT=120 bench $db incremental "--satisficing --no-race" "SAES-satisficing=$B/saes.lp" $sub
    TIMEOUT=120 bench $db incremental "$bound" "MAES-best=$G/maes_symmetry.lp+$B/saes_bound.lp" $sub
    TIMEOUT=120 bench $db restart "--plain" "SAES-plain=$B/saes.lp" $sub
    # --satisficing: the search raced against the stages, two processes a run: one at a time
    JOBS=1 TIMEOUT=120 bench $db incremental "--satisficing" "SAES-satisficing-raced=$B/saes.lp" $sub
    # the exact default since stop 22: the search raced against the stages (one at a time)
    JOBS=1 TIMEOUT=120 bench $db incremental "" "SAES-default-raced=$B/saes.lp" $sub
    "$M" report --db $db --format markdown --output $OUT/scale-configs-report.md --plot $OUT/scale-configs-cactus.png --log-y
    lengths $db $OUT/scale-configs-lengths.md
    return
  fi
  "$M" generate --model extended --links 4,5,6,7,8,9,10 --angles 4,6 --per-class 1 --seed 2029 --out $INST/scale-ext
  "$M" generate --model simple --links 8,10 --angles 4,6 --per-class 1 --seed 2029 --out $INST/scale-std
  bench $db incremental "" "SAES-default-compact=$B/saes.lp" $INST/scale-ext
  bench $db restart "--plain" "SAES-plain=$B/saes.lp" $INST/scale-ext
  bench $db incremental "" "Standard-default=$B/standard.lp" $INST/scale-std
  bench $db restart "--plain" "Standard-plain=$B/standard.lp" $INST/scale-std
  "$M" report --db $db --format markdown --output $OUT/scale-report.md --plot $OUT/scale-cactus.png --log-y
}

satisficing() {
  # TIMEOUT_SAT=30 benchmarks/run.sh satisficing: the same at 30 s, in a store of its own
  local t=${TIMEOUT_SAT:-10}
  local db=$OUT/satisficing-${t}s.sqlite
  "$M" generate --model extended --links 6,8,10,12 --angles 4,6,8,12 --per-class 1 --seed 2030 --out $INST/satisficing-ext
  # the satisficing search alone (saes.lp recognised: knowledge files and search guidance),
  # and the same without the guidance (a --config of one's own leaves it out; auto is clingo's
  # default), side by side in one run; --no-race: the stores' rows from before the race
  TIMEOUT=$t bench $db incremental "--satisficing --no-race" "SAES-satisficing=$B/saes.lp" $INST/satisficing-ext
  TIMEOUT=$t bench $db incremental "--satisficing --config auto --no-race" "SAES-satisficing-unguided=$B/saes.lp" $INST/satisficing-ext
  # the default --satisficing: the search raced against the stages (two processes: one at a time)
  JOBS=1 TIMEOUT=$t bench $db incremental "--satisficing" "SAES-satisficing-raced=$B/saes.lp" $INST/satisficing-ext
  # two threads: clingo's portfolio, one guided, one with its own heuristic (run it with JOBS=1)
  TIMEOUT=$t bench $db incremental "--satisficing --threads 2" "SAES-satisficing-2-threads=$B/saes.lp" $INST/satisficing-ext
  # planning in stages: the goal two links at a time, each stage optimal (its own knowledge
  # files and lower bound), from the state the stages before reached; -2b: the stages' plans
  # no longer replayed one by one (the whole plan still is), the encoding read once
  # (SAES-stages-2, before that change, is kept in the stores made then)
  TIMEOUT=$t bench $db incremental "--stages 2" "SAES-stages-2b=$B/saes.lp" $INST/satisficing-ext
  "$M" report --db $db --format markdown --output $OUT/satisficing-${t}s-report.md
  lengths $db $OUT/satisficing-${t}s-lengths.md
  cat $OUT/satisficing-${t}s-lengths.md
}

fd() {
  # issue 15: clingo and Fast Downward (the extra .[fd]) on the same generated objects, one run
  # each, serially; the wall time of the whole command, and what its JSON says
  local out=$OUT/fd.tsv
  "$M" generate --model extended --links 4,6,8 --angles 4,8 --per-class 1 --seed 0 --out $INST/fd-ext
  printf "instance\tplanner\tencoding\tstatus\tlength\toptimal\twall_s\n" > $out
  local runs=("clingo||saes" "clingo-sat|--satisficing|saes" "clingo||maes" "fd-hmax|--backend fd|saes"
    "fd-blind|--backend fd --fd-config blind|saes" "fd-lama|--backend fd --satisficing|saes"
    "fd-hmax|--backend fd|maes")
  for inst in $(find $INST/fd-ext -name '*.lp' | sort); do
    for run in "${runs[@]}"; do
      IFS='|' read -r name opts enc <<< "$run"
      local file=$B/saes.lp
      [ "$enc" = maes ] && file=$G/maes.lp
      local t0 t1 json
      t0=$(date +%s.%N)
      # shellcheck disable=SC2086
      json=$("$M" plan $file "$inst" --timeout "$TIMEOUT" --json $opts 2>/dev/null | tail -1 || true)
      t1=$(date +%s.%N)
      printf "%s\t%s\t%s\t%s\t%s\n" "$inst" "$name" "$enc" \
        "$(echo "$json" | .venv/bin/python -c 'import json,sys; d=json.load(sys.stdin); print(d["status"], d["length"], d["optimal"], sep="\t")' 2>/dev/null || echo error)" \
        "$(echo "$t1 - $t0" | bc)" >> $out
    done
  done
}

for section in "${@:-all}"; do
  case "$section" in
    planner) planner ;;
    macros) macros ;;
    study) study ;;
    scale) scale ;;
    satisficing) satisficing ;;
    fd) fd ;;
    all) planner; macros; study ;;
    *) echo "unknown section: $section (planner, macros, study, scale, satisficing, fd, all)" >&2; exit 2 ;;
  esac
done
