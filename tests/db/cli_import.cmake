# End-to-end test of `mopred import` and `mopred db ...` on the hugmp-reach corpus.
# -DMOPRED=<mopred binary> -DDATA=<shared data folder> -DSOURCE=<source dir> -DSCRATCH=<dir>
set(root "${DATA}/hugmp-reach")
if(NOT EXISTS "${root}/trials.csv")
  message("SKIPPED: real data not found at ${root} (set -DMOPRED_SHARED_DATA)")
  return()
endif()
file(REMOVE_RECURSE "${SCRATCH}")
file(MAKE_DIRECTORY "${SCRATCH}")
set(db "${SCRATCH}/hugmp.db")
file(GLOB_RECURSE trc RELATIVE "${root}" "${root}/*.trc")
list(LENGTH trc n)
if(NOT n EQUAL 1522)
  message(FATAL_ERROR "expected 1522 TRC files under ${root}, found ${n}")
endif()

function(run expect_rc expect_out)
  execute_process(COMMAND "${MOPRED}" ${ARGN} WORKING_DIRECTORY "${root}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "mopred ${ARGN}: exit ${rc}, expected ${expect_rc}\n${out}\n${err}")
  endif()
  if(NOT "${err}${out}" MATCHES "${expect_out}")
    message(FATAL_ERROR "mopred ${ARGN}: output does not match '${expect_out}':\n${out}\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

set(map "${SOURCE}/linkages/maps/hugmp-reach.json")
run(0 "imported 1522 trials from 1522 files, 0 skipped as already imported, 0 discarded, 0 errors"
  import ${trc} --db "${db}" --linkage arm3 --map "${map}" --meta trials.csv)
run(0 "imported 0 trials from 0 files, 1522 skipped as already imported, 0 discarded, 0 errors"
  import ${trc} --db "${db}" --linkage arm3 --map "${map}" --meta trials.csv)
run(0 "schema version 2.*trials: 1522.*subjects: 5.*arm3 v1=1522.*tasks: 1=306" db info --db "${db}")
run(0 "S03 +2 .*S03/S03_rep01_task2_m1.trc" db list --db "${db}" --subject S03 --task 2)
run(0 "trial 1 .*written to" db export --db "${db}" --trial 1 --out "${SCRATCH}/t1.trc")
run(0 "written to" db export --db "${db}" --trial 1 --out "${SCRATCH}/t1.json")
run(1 "unknown motion file extension '.xyz'" db export --db "${db}" --trial 1 --out "${SCRATCH}/t1.xyz")
run(1 "no trial with id 999999" db export --db "${db}" --trial 999999 --out "${SCRATCH}/t.trc")
# A failing file is reported by name, the others are imported, exit 1.
file(WRITE "${SCRATCH}/broken.trc" "not a trc file\n")
run(1 "error: ${SCRATCH}/broken.trc: line 1.*imported 1 trials from 1 files, 0 skipped as already imported, 0 discarded, 1 errors"
  import "${SCRATCH}/broken.trc" S01/S01_rep01_task1_m1.trc --db "${SCRATCH}/other.db" --linkage arm3
  --subject S01 --stature 1.75)
file(WRITE "${SCRATCH}/notadb.db" "hello, this is not a database at all; no header here ............................................\n")
run(1 "notadb.db: not a mopred database" db info --db "${SCRATCH}/notadb.db")
file(REMOVE_RECURSE "${SCRATCH}")
