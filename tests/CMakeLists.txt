find_package(GTest CONFIG REQUIRED)
# Debian's GTest config exports gtest only; gmock (for matchers) comes from libgmock-dev.
if(NOT TARGET GTest::gmock)
  find_library(FORMATION_GMOCK_LIBRARY gmock REQUIRED)
  add_library(GTest::gmock UNKNOWN IMPORTED)
  set_target_properties(GTest::gmock PROPERTIES IMPORTED_LOCATION ${FORMATION_GMOCK_LIBRARY}
                        INTERFACE_LINK_LIBRARIES GTest::gtest)
endif()
include(GoogleTest)

add_executable(formation_tests
  world_loader_test.cpp
  controller_test.cpp
  simulation_test.cpp
  run_test.cpp
  strategies_test.cpp
  shape_test.cpp
  stall_test.cpp
  paths_test.cpp
  hardening_test.cpp
  faults_test.cpp
  network_test.cpp
  sweep_test.cpp
  sensing_test.cpp
  plugin_test.cpp
  parallel_test.cpp
  robots_test.cpp
  rooms_test.cpp
  safety_test.cpp
  docs_test.cpp
  temp_name_spy.cpp
)
target_link_libraries(formation_tests PRIVATE formation_core GTest::gmock GTest::gtest_main)
# A plug-in whose registration throws half-way (plugin_test.cpp loads it).
add_library(test_throwing_plugin MODULE plugins/throwing_plugin.cpp)
target_link_libraries(test_throwing_plugin PRIVATE formation_core)
add_dependencies(formation_tests test_throwing_plugin)
target_compile_definitions(formation_tests PRIVATE
  FORMATION_THROWING_PLUGIN="$<TARGET_FILE:test_throwing_plugin>"
  FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FORMATION_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
  FORMATION_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_compile_options(formation_tests PRIVATE -Wall -Wextra)
# The tests of internal pieces (assignment, graphs) include their headers from src/.
target_include_directories(formation_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
gtest_discover_tests(formation_tests DISCOVERY_TIMEOUT 60)

# The command line, through ctest: exit codes and messages.
set(EXPECT_EXIT ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
function(cli_test name code regex)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECTED=${code} "-DREGEX=${regex}" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${EXPECT_EXIT} -- $<TARGET_FILE:formation> ${ARGN})
endfunction()

# The same, and a path that must be ABSENT or PRESENT afterwards.
function(cli_test_path name code regex which path)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECTED=${code} "-DREGEX=${regex}" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                   -D${which}=${path} -P ${EXPECT_EXIT} -- ${ARGN})
endfunction()

cli_test(help 0 "Usage:.*run.*check.*Exit codes" --help)
cli_test(run_help 0 "Usage:.*--out.*trajectory.csv" run --help)
cli_test(version 0 "formation ${PROJECT_VERSION} \\(Box2D" --version)
cli_test(no_subcommand 2 "subcommand is required")
cli_test(validate_controllers 0 "apf.*leader_follower.*virtual_structure.*consensus.*distance.*behavior" validate --controllers)
cli_test(validate_nothing 2 "name at least one world file" validate)
cli_test(unknown_subcommand 2 "unknown command 'frobnicate'" frobnicate)
cli_test(unknown_option 2 "--bogus" run --bogus ${PROJECT_SOURCE_DIR}/worlds/paper.yaml)
cli_test(missing_file 2 "no_such_world.yaml:1:1: error: cannot read" run no_such_world.yaml)
cli_test(bad_world 2 "unknown_key.yaml:7:3: error: unknown key 'alpah' in controller"
         run ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown_key.yaml)
cli_test(no_path 2 "no_path.yaml:8:7: error: plan: no path from \\(-5, 0\\) to \\(10, 0\\) with clearance 0.7 m"
         validate ${CMAKE_CURRENT_SOURCE_DIR}/data/no_path.yaml)
cli_test_path(no_path_writes_nothing 2 "error: plan: no path" ABSENT ${CMAKE_CURRENT_BINARY_DIR}/no_path_out
              $<TARGET_FILE:formation> run ${CMAKE_CURRENT_SOURCE_DIR}/data/no_path.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/no_path_out)
cli_test(check_fails 1 "FAIL .*expect_fail.yaml: expected collision_free"
         check ${CMAKE_CURRENT_SOURCE_DIR}/data/expect_fail.yaml)
cli_test(quiet_failure 1 "expect_fail.yaml: expectation failed: expected collision_free"
         run --quiet ${CMAKE_CURRENT_SOURCE_DIR}/data/expect_fail.yaml)
cli_test(check_bad_world 2 "FAIL .*unknown_key.yaml: bad world file"
         check ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown_key.yaml)
cli_test(validate 0 "OK .*paper.yaml: apf, 4 robots, 3 obstacles" validate ${PROJECT_SOURCE_DIR}/worlds/paper.yaml)
# --set changes the world as if written in it (before or after the file), and its errors name it.
cli_test(set_changes_world 0 "OK .*paper.yaml: leader_follower, 4 robots, 3 obstacles, 500 steps of 0.01 s, shape wedge"
         validate --set time.duration=5 ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --set controller.type=leader_follower
         --set "formation={shape: wedge, spacing: 2.5}")
cli_test(set_bad_value 2 "--set controller.beta=abc:1:17: error: controller.beta must be a number"
         run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --set controller.beta=abc)
cli_test(set_no_equals 2 "--set beta:1:1: error: expected KEY=VALUE"
         figure ${PROJECT_SOURCE_DIR}/worlds/paper.yaml -o x.png --set beta)
# A sweep file given where a world belongs is named as one, at its base key, with exit 2
# (before, "unknown key 'base' in the world").
foreach(sub check run validate compare)
  cli_test(${sub}_sweep_file 2
           "paper_beta.yaml:5:1: error: this is a sweep file \\(it has 'base' and 'vary'\\), not a world: run it with .formation sweep"
           ${sub} ${PROJECT_SOURCE_DIR}/worlds/sweeps/paper_beta.yaml)
endforeach()
# YAML alias cycles and alias bombs are refused at the alias before any tree is built, in
# --set, in a world file and in a sweep file (before: a crash in mark_tree, "invalid node",
# or gigabytes of expansion).
cli_test(set_alias_cycle 2 "--set stall=&x \\[\\*x\\]:1:11: error: this alias is inside the node its anchor names"
         validate ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --set "stall=&x [*x]")
cli_test(world_alias_cycle 2 "alias_cycle.yaml:3:12: error: this alias is inside the node its anchor names"
         validate ${CMAKE_CURRENT_SOURCE_DIR}/data/alias_cycle.yaml)
cli_test(sweep_alias_cycle 2 "sweep_alias_cycle.yaml:3:14: error: this alias is inside the node its anchor names"
         sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_alias_cycle.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_alias_out)
# The same bomb after a first, short YAML document (found by the sweep fuzzer: the count
# read one document while LoadAll read them all, and took minutes): a second document is
# refused before anything is built.
cli_test(set_alias_bomb_second_document 2 ":1:10: error: the value holds more than one YAML document"
         validate ${PROJECT_SOURCE_DIR}/worlds/paper.yaml "--set=stall=[x], [&a [x,x,x,x,x,x,x,x,x], &b [*a,*a,*a,*a,*a,*a,*a,*a,*a], &c [*b,*b,*b,*b,*b,*b,*b,*b,*b], &d [*c,*c,*c,*c,*c,*c,*c,*c,*c], &e [*d,*d,*d,*d,*d,*d,*d,*d,*d], &f [*e,*e,*e,*e,*e,*e,*e,*e,*e], &g [*f,*f,*f,*f,*f,*f,*f,*f,*f], &h [*g,*g,*g,*g,*g,*g,*g,*g,*g], &i [*h,*h,*h,*h,*h,*h,*h,*h,*h]]")
# Bytes on which yaml-cpp 0.7's LoadAll yields empty documents for ever (found by the
# sweep fuzzer; before: minutes, then gigabytes).
add_test(NAME cli.set_endless_documents
         COMMAND ${CMAKE_COMMAND} -DEXPECTED=2 "-DREGEX=:1:[0-9]+: error: the value holds more than one YAML document"
                 -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${EXPECT_EXIT}
                 -- sh -c "timeout 20 $<TARGET_FILE:formation> validate ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --set \"$(cat ${CMAKE_CURRENT_SOURCE_DIR}/data/set_endless_documents.txt)\"")
cli_test(set_alias_bomb 2 ":1:201: error: the value holds more than 1000000 YAML nodes.*an alias counts as the nodes it repeats"
         validate ${PROJECT_SOURCE_DIR}/worlds/paper.yaml "--set=stall=[&a [x,x,x,x,x,x,x,x,x], &b [*a,*a,*a,*a,*a,*a,*a,*a,*a], &c [*b,*b,*b,*b,*b,*b,*b,*b,*b], &d [*c,*c,*c,*c,*c,*c,*c,*c,*c], &e [*d,*d,*d,*d,*d,*d,*d,*d,*d], &f [*e,*e,*e,*e,*e,*e,*e,*e,*e], &g [*f,*f,*f,*f,*f,*f,*f,*f,*f], &h [*g,*g,*g,*g,*g,*g,*g,*g,*g], &i [*h,*h,*h,*h,*h,*h,*h,*h,*h]]")
# Sweeps whose columns would not say what ran, refused at the key (before: two columns
# with the last value's results, or a seed,seed header while the runs used 0 and 1).
cli_test(sweep_key_twice 2 "sweep_key_twice.yaml:4:3: error: 'controller.beta' names the same place as 'controller.beta'"
         sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_key_twice.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_dup_out)
cli_test(sweep_same_robot_twice 2
         "sweep_same_robot_twice.yaml:4:3: error: 'robots.leader.mass' names the same place as 'robots.0.mass' \\(both are robots.0.mass\\)"
         sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_same_robot_twice.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_dup_out)
cli_test(sweep_seed_and_trials 2 "sweep_seed_and_trials.yaml:3:3: error: seed cannot be varied beside trials"
         sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_seed_and_trials.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_dup_out)
# Nine lists of 1,000 values: 10^27 runs, which wrapped int64 to -6930898827444486144 and
# ran nothing with exit 0; now refused at the third key, where the count passes the cap.
set(_thousand "")
foreach(i RANGE 1 1000)
  string(APPEND _thousand "${i},")
endforeach()
string(REGEX REPLACE ",$" "" _thousand "${_thousand}")
set(_big "base: ${PROJECT_SOURCE_DIR}/worlds/paper.yaml\nvary:\n")
foreach(k beta alpha sigma damping goal_gain max_speed max_accel robot_range obstacle_range)
  string(APPEND _big "  controller.${k}: [${_thousand}]\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/sweep_overflow.yaml "${_big}")
cli_test(sweep_run_count_overflow 2 "sweep_overflow.yaml:5:3: error: the sweep makes more than 10,000,000 runs"
         sweep ${CMAKE_CURRENT_BINARY_DIR}/sweep_overflow.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_overflow_out)
# Messages that said something untrue (before: "the world made with  is bad", "got 'inf'"
# for a finite range, "not valid YAML: bad file" for deep nesting) or said nothing (a
# second YAML document in a --set value was dropped without a word).
cli_test(sweep_bad_base 2 "sweep_bad_base.yaml:1:1: error: the base world is bad: .*overlaps robot 'a'"
         sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_bad_base.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_msg_out)
cli_test(sweep_range_too_wide 2 "sweep_range_too_wide.yaml:2:59: error: sample.ranges.controller.beta is wider than a double can hold"
         sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_range_too_wide.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_msg_out)
cli_test(set_two_documents 2 ":2:1: error: the value holds more than one YAML document"
         validate ${PROJECT_SOURCE_DIR}/worlds/paper.yaml "--set=controller.beta=2\n---\n3")
string(REPEAT "[" 600 _open)
string(REPEAT "]" 600 _close)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/deep.yaml "a: ${_open}${_close}\n")
cli_test(deep_nesting 2 "deep.yaml:1:[0-9]+: error: not valid YAML here: lists or mappings nest 500 deep, deeper than yaml-cpp reads"
         validate ${CMAKE_CURRENT_BINARY_DIR}/deep.yaml)
# A shard task loads only its own runs' worlds (before: every task re-checked all of them,
# about 17 minutes at the 10,000,000-run cap): shard 0/2 of a sweep whose run 1 is bad
# runs run 0, while the whole sweep is refused at the bad value.
cli_test(sweep_shard_checks_its_own_runs 0 "shard done"
         sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_one_bad_value.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_shard_own
         --shard 0/2 --force)
cli_test(sweep_whole_checks_every_run 2 "sweep_one_bad_value.yaml:3:24: error: controller.beta must be >= 0"
         sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_one_bad_value.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_whole_bad)
# formation sweep: the shipped sweep runs (3 points of it), its errors point at the sweep file.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/sweep_small.yaml
     "base: ${PROJECT_SOURCE_DIR}/worlds/sweeps/random_field.yaml\nvary:\n  controller.beta: [0.5, 2]\ntrials: 2\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad.yaml
     "base: ${PROJECT_SOURCE_DIR}/worlds/sweeps/random_field.yaml\nvary:\n  controller.beta: [1, -2]\n")
cli_test(sweep_runs 0 "2 points x 2 trials = 4 runs; ran 4.*of 4 met their expect block; wrote"
         sweep ${CMAKE_CURRENT_BINARY_DIR}/sweep_small.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_out --force -j 2)
cli_test(sweep_shipped 0 "5 points x 20 trials = 100 runs; ran 100 .*wrote .*runs.csv and stats.csv"
         sweep ${PROJECT_SOURCE_DIR}/worlds/sweeps/paper_beta.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_shipped --force)
add_test(NAME cli.sweep_interrupted
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sweep_interrupted.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}/worlds
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep_interrupted)
set_tests_properties(cli.sweep_interrupted PROPERTIES PASS_REGULAR_EXPRESSION "PASS: interrupted after"
                     FAIL_REGULAR_EXPRESSION "FAIL:")
add_test(NAME cli.sweep_records_checked
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sweep_records.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}/worlds
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep_records)
set_tests_properties(cli.sweep_records_checked PROPERTIES PASS_REGULAR_EXPRESSION "PASS: only this sweep's records"
                     FAIL_REGULAR_EXPRESSION "FAIL:")
if(FORMATION_BUILD_RENDERER)
  set(_umask_renderer 1)
else()
  set(_umask_renderer 0)
endif()
add_test(NAME cli.outputs_follow_the_umask
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/umask_modes.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}/worlds
                 ${CMAKE_CURRENT_BINARY_DIR}/umask_modes ${_umask_renderer})
set_tests_properties(cli.outputs_follow_the_umask PROPERTIES PASS_REGULAR_EXPRESSION "PASS: outputs follow the umask"
                     FAIL_REGULAR_EXPRESSION "FAIL:")
add_test(NAME cli.escape_rates
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/escape_rates.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}/worlds
                 ${CMAKE_CURRENT_BINARY_DIR}/escape_rates)
set_tests_properties(cli.escape_rates PROPERTIES PASS_REGULAR_EXPRESSION "PASS: every escape"
                     FAIL_REGULAR_EXPRESSION "FAIL")
add_test(NAME cli.threads_same_bytes
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/threads_same_bytes.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}/worlds
                 ${CMAKE_CURRENT_BINARY_DIR}/threads_same_bytes ${CMAKE_CURRENT_SOURCE_DIR}/data/threads_formation.yaml)
set_tests_properties(cli.threads_same_bytes PROPERTIES PASS_REGULAR_EXPRESSION "PASS: same bytes"
                     FAIL_REGULAR_EXPRESSION "FAIL:")
# Box2D's profiling timers are no-ops wherever libformation is loaded (src/box2d_timer.cpp):
# a probe linked with it reads a zero profile, the same probe with libbox2d alone (the
# negative control) reads Box2D's own times, and the command and the Python module bind
# libbox2d's timer calls to libformation.
add_executable(box2d_timer_probe box2d_timer_probe.cpp)
target_compile_definitions(box2d_timer_probe PRIVATE FORMATION_PROBE_WITH_CORE=1)
target_link_libraries(box2d_timer_probe PRIVATE formation_core box2d::box2d)
add_executable(box2d_timer_probe_stock box2d_timer_probe.cpp)
target_link_libraries(box2d_timer_probe_stock PRIVATE box2d::box2d)
if(FORMATION_BUILD_PYTHON AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(_timer_python ${Python3_EXECUTABLE})
else()
  set(_timer_python "")
endif()
add_test(NAME cli.box2d_timers_are_no_ops
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/box2d_timers.sh $<TARGET_FILE:formation> $<TARGET_FILE:box2d_timer_probe>
                 $<TARGET_FILE:box2d_timer_probe_stock> ${PROJECT_SOURCE_DIR}/worlds/paper.yaml "${_timer_python}"
                 ${PROJECT_BINARY_DIR}/python)
set_tests_properties(cli.box2d_timers_are_no_ops PROPERTIES PASS_REGULAR_EXPRESSION "PASS: Box2D's timers"
                     FAIL_REGULAR_EXPRESSION "FAIL:")
# The installed package, used by an out-of-tree project (examples/custom_controller).
add_test(NAME package.custom_controller
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/package_test ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_FLAGS}"
                 "${CMAKE_EXE_LINKER_FLAGS}")
set_tests_properties(package.custom_controller PROPERTIES PASS_REGULAR_EXPRESSION "PASS: installed"
                     FAIL_REGULAR_EXPRESSION "FAIL:" TIMEOUT 300)
# The Python module (tests/python, pytest): one ctest per file. A sanitized module cannot
# load into Debian's (unsanitized) python3, so those builds report them skipped.
if(FORMATION_BUILD_PYTHON)
  file(GLOB _python_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/python ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${_python_tests})
    string(REGEX REPLACE "^test_(.*)\\.py$" "\\1" name ${file})
    if(CMAKE_CXX_FLAGS MATCHES "sanitize")
      add_test(NAME python.${name} COMMAND sh -c "echo 'SKIP: the module is built with sanitizers'; exit 77")
    else()
      add_test(NAME python.${name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/${file})
      set_tests_properties(python.${name} PROPERTIES ENVIRONMENT
        "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FORMATION_WORLDS=${PROJECT_SOURCE_DIR}/worlds;PYTHONDONTWRITEBYTECODE=1")
    endif()
    set_tests_properties(python.${name} PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
# The generated Slurm scripts and printed shard commands, with hostile folder names, run
# by sh in a scratch folder (no Slurm needed).
add_test(NAME cli.slurm_scripts_hostile_names
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_scripts_hostile.sh $<TARGET_FILE:formation>
                 ${PROJECT_SOURCE_DIR}/worlds ${CMAKE_CURRENT_BINARY_DIR}/slurm_hostile)
set_tests_properties(cli.slurm_scripts_hostile_names PROPERTIES PASS_REGULAR_EXPRESSION "PASS: hostile names"
                     FAIL_REGULAR_EXPRESSION "FAIL:")
# A real Slurm cluster (scripts/with-local-slurm.sh brings one up): skipped without one.
# Its folder's name holds a space and a '%', which the #SBATCH lines must carry.
add_test(NAME slurm.sweep_array
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}/worlds
                 "${CMAKE_CURRENT_BINARY_DIR}/slurm sweep 50%")
set_tests_properties(slurm.sweep_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 300
                     FAIL_REGULAR_EXPRESSION "FAIL:" RESOURCE_LOCK slurm)
# The same with a plug-in controller (the example's, built here): each shard's and the
# merge job's command must load it as the submitting command did.
add_library(test_pursuit MODULE ${PROJECT_SOURCE_DIR}/examples/custom_controller/pursuit.cpp
                                ${PROJECT_SOURCE_DIR}/examples/custom_controller/pursuit_plugin.cpp)
target_link_libraries(test_pursuit PRIVATE formation_core)
# --plugin repeats, as README says and the shard commands write it (before: "At Most 1
# required but received 2").
# A plug-in's law on differential-drive robots: it sees control points, unchanged.
cli_test(plugin_on_differential_drive 0 "PASS .*pursuit, 12000 steps, no contact, goal at t=.*formed at"
         check ${PROJECT_SOURCE_DIR}/examples/custom_controller/pursuit.yaml --plugin $<TARGET_FILE:test_pursuit>
         --set "robot_defaults.model={type: differential_drive, max_speed: 1.5, max_angular_speed: 3}" --set "obstacles=[]")
cli_test(plugin_twice 0 "pursuit .*test_half_first .*test_half_second"
         validate --plugin $<TARGET_FILE:test_pursuit> --plugin $<TARGET_FILE:test_throwing_plugin> --controllers)
add_test(NAME slurm.sweep_plugin
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}/worlds
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm_sweep_plugin $<TARGET_FILE:test_pursuit>
                 ${PROJECT_SOURCE_DIR}/examples/custom_controller/pursuit.yaml)
set_tests_properties(slurm.sweep_plugin PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 300
                     FAIL_REGULAR_EXPRESSION "FAIL:" RESOURCE_LOCK slurm)
if(FORMATION_BUILD_RENDERER)
  set_tests_properties(cli.sweep_runs PROPERTIES FIXTURES_SETUP sweep_out)
  cli_test_path(sweep_figure 0 "wrote .*sweep_figure.png \\(1 line\\)" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/sweep_figure.png
                $<TARGET_FILE:formation> sweep --figure ${CMAKE_CURRENT_BINARY_DIR}/sweep_out/runs.csv --x controller.beta
                -o ${CMAKE_CURRENT_BINARY_DIR}/sweep_figure.png --force --size 320x200)
  cli_test_path(sweep_figure_bad_column 2 "--y: runs.csv has no column 'succes'" ABSENT ${CMAKE_CURRENT_BINARY_DIR}/sweep_nofig.png
                $<TARGET_FILE:formation> sweep --figure ${CMAKE_CURRENT_BINARY_DIR}/sweep_out/runs.csv --x controller.beta
                --y succes -o ${CMAKE_CURRENT_BINARY_DIR}/sweep_nofig.png)
  set_tests_properties(cli.sweep_figure cli.sweep_figure_bad_column PROPERTIES FIXTURES_REQUIRED sweep_out)
endif()
# The safety filters' sweep: its table, paired comparison and categorical figures, and their errors.
set(_filters ${CMAKE_CURRENT_BINARY_DIR}/sweep_filters)
cli_test(sweep_filters 0 "30 runs" sweep ${PROJECT_SOURCE_DIR}/worlds/sweeps/safety_filters.yaml --out ${_filters} --force)
set_tests_properties(cli.sweep_filters PROPERTIES FIXTURES_SETUP sweep_filters)
cli_test(sweep_table_md 0 "[|] safety.type [|] n [|] success \\[95% CI\\] [|] collision_free [|].*[|] none [|] 10 [|] 0[.][0-9][0-9] \\[0[.][0-9][0-9], 0[.][0-9][0-9]\\] [|].*[|] orca [|] 10 [|] 1[.]00 \\[0[.]72, 1[.]00\\]"
         sweep --table md ${_filters} --metrics collision_free,control_effort)
cli_test(sweep_table_latex 0 "begin[{]tabular[}].*control[\\]_effort.*pm.*end[{]tabular[}]"
         sweep --table latex ${_filters} --metrics control_effort)
cli_test(sweep_table_bad_metric 2 "stats.csv: no statistics of 'effort'" sweep --table md ${_filters} --metrics effort)
cli_test(sweep_compare 0 "kind,metric,pairs,.*rate,collision_free,10,0[.][0-9]+,1,,,,,0,[0-9]+,0[.]0[0-9]+.*metric,control_effort,10,"
         sweep --compare safety.type=none,orca ${_filters})
cli_test(sweep_compare_bad_key 2 "'controller.beta' is not a varied key of this sweep \\(it varies: safety.type\\)"
         sweep --compare controller.beta=1,2 ${_filters})
cli_test(sweep_compare_bad_value 2 "no run has safety.type = rvo \\(its values: cbf, none, orca\\)"
         sweep --compare safety.type=none,rvo ${_filters})
cli_test(sweep_compare_bad_form 2 "--compare: must be KEY=A,B" sweep --compare safety.type ${_filters})
# docs/sweeps.md's table of the filters' sweep is the command's output, line for line.
add_test(NAME docs.sweep_filters_table
         COMMAND sh -c "$<TARGET_FILE:formation> sweep --table md ${_filters} --metrics collision_free,contacts,time_to_goal,control_effort,safety_interventions | head -5 > ${_filters}_table.md && grep -A4 '^| safety.type | n |' ${PROJECT_SOURCE_DIR}/docs/sweeps.md | diff ${_filters}_table.md - && echo 'PASS: the docs table is the output'")
set_tests_properties(docs.sweep_filters_table PROPERTIES PASS_REGULAR_EXPRESSION "PASS: the docs table" FIXTURES_REQUIRED sweep_filters)
set_tests_properties(cli.sweep_table_md cli.sweep_table_latex cli.sweep_table_bad_metric cli.sweep_compare
                     cli.sweep_compare_bad_key cli.sweep_compare_bad_value cli.sweep_compare_bad_form
                     PROPERTIES FIXTURES_REQUIRED sweep_filters)
if(FORMATION_BUILD_RENDERER)
  cli_test_path(sweep_figure_bars 0 "wrote .*filters_bars.png \\(1 set of bars\\)" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/filters_bars.png
                $<TARGET_FILE:formation> sweep --figure ${_filters}/runs.csv --x safety.type --y success
                -o ${CMAKE_CURRENT_BINARY_DIR}/filters_bars.png --force --size 320x200)
  cli_test_path(sweep_figure_box 0 "wrote .*filters_box.png \\(1 set of boxes\\)" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/filters_box.png
                $<TARGET_FILE:formation> sweep --figure ${_filters}/runs.csv --x safety.type --y control_effort --kind box
                -o ${CMAKE_CURRENT_BINARY_DIR}/filters_box.png --force --size 320x200)
  cli_test(sweep_figure_lines_of_names 2 "--kind: lines need numbers on the x axis, and safety.type has names"
           sweep --figure ${_filters}/runs.csv --x safety.type --kind lines -o x.png)
  cli_test(sweep_figure_box_of_a_rate 2 "--kind: a box plot shows a metric's spread; success is a rate"
           sweep --figure ${_filters}/runs.csv --x safety.type --kind box -o x.png)
  set_tests_properties(cli.sweep_figure_bars cli.sweep_figure_box cli.sweep_figure_lines_of_names
                       cli.sweep_figure_box_of_a_rate PROPERTIES FIXTURES_REQUIRED sweep_filters)
endif()
cli_test(sweep_bad_value 2 "sweep_bad.yaml:3:24: error: controller.beta must be .* \\(vary.controller.beta\\)"
         sweep ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad_out)
cli_test(sweep_bad_shard 2 "--shard: expected I/K with 0 <= I < K"
         sweep ${CMAKE_CURRENT_BINARY_DIR}/sweep_small.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_shard_out --shard 8/8)
cli_test(sweep_shards 0 "prepared .*sweep_shards_out for 3 shards of 4 runs.*--shard 2/3 --resume.*--merge"
         sweep ${CMAKE_CURRENT_BINARY_DIR}/sweep_small.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_shards_out --shards 3 --force)
cli_test(sweep_merge_missing 2 "no sweep.json; not a sweep folder" sweep --merge ${CMAKE_CURRENT_BINARY_DIR})
cli_test(set_unknown_robot 2 "--set robots.follower9.mass=3:1:8: error: no entry named 'follower9' in 'robots'"
         check ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --set robots.follower9.mass=3)

# Outputs that cannot fit are refused before the run (at least 2.4 TB of trajectory here), and
# a write that fails during it (a file-size limit standing in for a full disk) stops the
# run at once with an output error; neither leaves the folder.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/huge_output.yaml
     "time: {dt: 0.01, duration: 20000}\ngoal: {position: [500, 0]}\nrobots:\n  - {name: L, position: [200, 0], leader: true}\n"
     "  - {generate: grid, origin: [-100, -100], rows: 100, cols: 200, spacing: 1.2}\n")
cli_test_path(out_cannot_fit 2 "the run writes at least 2.4 TB .*20001 robots x 2000002 recorded states.* are free there.*--no-space-check"
              ABSENT ${CMAKE_CURRENT_BINARY_DIR}/cli_out/huge
              $<TARGET_FILE:formation> run ${CMAKE_CURRENT_BINARY_DIR}/huge_output.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_out/huge)
cli_test_path(out_write_fails 2 "cannot write an output file: File too large"
              ABSENT ${CMAKE_CURRENT_BINARY_DIR}/cli_out/limited
              sh -c "ulimit -f 200 && exec $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/crowd.yaml --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/cli_out/limited")

# Refuses a non-empty --out folder and writes nothing into it.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/nonempty_out/keep.txt "not the tool's\n")
cli_test(out_not_empty 2 "not empty; pass --force"
         run ${PROJECT_SOURCE_DIR}/worlds/open_field.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/nonempty_out)

# Ctrl-C during a run: exit 130, and the --out folder it created is gone again.
add_test(NAME cli.interrupted
         COMMAND ${CMAKE_COMMAND} -DEXPECTED=130 "-DREGEX=interrupted: stopped at step" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                 -DABSENT=${CMAKE_CURRENT_BINARY_DIR}/interrupted_out -P ${EXPECT_EXIT}
                 -- timeout --preserve-status -s INT 1 $<TARGET_FILE:formation> run
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/long.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/interrupted_out)

# Ctrl-C while loading: a FIFO nobody writes blocks open(); SIGINT ends it with 130.
add_test(NAME cli.interrupted_loading
         COMMAND ${CMAKE_COMMAND} -DEXPECTED=130 "-DREGEX=interrupted" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${EXPECT_EXIT} -- sh -c "rm -f fifo.yaml && mkfifo fifo.yaml && timeout -k 5 --preserve-status -s INT 1 $<TARGET_FILE:formation> validate fifo.yaml")
# ... and while generating and checking a million robots. That takes about 1.1 s
# uninterrupted in a Release build on this machine (the loader got faster), so the signal
# comes at 0.3 s: a signal at 1 s raced the end of the load and the test failed in CI.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/slow_generator.yaml
     "goal: {position: [10, 0]}\nrobots:\n  - {name: a, position: [-50, 0], leader: true}\n"
     "  - {generate: grid, origin: [0, 0], rows: 999, cols: 1000, spacing: 1.5}\n")
add_test(NAME cli.interrupted_generating
         COMMAND ${CMAKE_COMMAND} -DEXPECTED=130 "-DREGEX=interrupted: stopped while loading slow_generator.yaml" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${EXPECT_EXIT} -- timeout -k 5 --preserve-status -s INT 0.3 $<TARGET_FILE:formation> validate slow_generator.yaml)
# ... and while yaml-cpp parses a long file: 140,000 list entries, 980,009 nodes, just under
# kMaxYamlNodes, so both the node count and the parse proper run (about 7 s uninterrupted).
add_test(NAME cli.interrupted_parsing
         COMMAND ${CMAKE_COMMAND} -DEXPECTED=130 "-DREGEX=interrupted: stopped while parsing long.yaml" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${EXPECT_EXIT} -- sh -c "printf 'goal: {position: [1, 0]}\\nrobots:\\n' > long.yaml && yes '  - {name: r, position: [1, 2]}' | head -n 140000 >> long.yaml && timeout -k 5 --preserve-status -s INT 1 $<TARGET_FILE:formation> validate long.yaml")

# A sweep's files go through the same bounded reader: /dev/zero as the sweep file or as
# its base world is refused at once (before: read without limit, deaf to Ctrl-C), and
# Ctrl-C on a FIFO sweep file exits 130 (before: 2, "Interrupted system call").
cli_test(sweep_endless_file 2 "/dev/zero:1:1: error: the sweep file is larger than 64 MiB" sweep /dev/zero --out zero_out)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/sweep_zero_base.yaml "base: /dev/zero\nvary:\n  controller.beta: [1]\n")
cli_test(sweep_endless_base 2 "sweep_zero_base.yaml:1:7: error: the base world is larger than 64 MiB"
         sweep ${CMAKE_CURRENT_BINARY_DIR}/sweep_zero_base.yaml --out zero_out)
add_test(NAME cli.interrupted_sweep_fifo
         COMMAND ${CMAKE_COMMAND} -DEXPECTED=130 "-DREGEX=interrupted: stopped while reading sweep_fifo.yaml"
                 -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${EXPECT_EXIT}
                 -- sh -c "rm -f sweep_fifo.yaml && mkfifo sweep_fifo.yaml && timeout -k 5 --preserve-status -s INT 1 $<TARGET_FILE:formation> sweep sweep_fifo.yaml --out fifo_out")

# Drawing from the command line: options, and the renderer's failures (exit 4) leaving nothing.
if(FORMATION_BUILD_RENDERER)
  set(paper ${PROJECT_SOURCE_DIR}/worlds/paper.yaml)
  # cli_test_path(NAME CODE REGEX ABSENT|PRESENT PATH COMMAND...): PATH must be absent (or present) afterwards.
  set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  cli_test(figure_help 0 "Usage:.*--at.*fading" figure --help)
  cli_test(run_help_drawing 0 "--frames.*--frame-every.*--video.*--size.*--heatmap" run --help)
  cli_test_path(frames 0 "frames +16 in .*frame_000000.png" PRESENT ${cli_out}/frames
                  $<TARGET_FILE:formation> run ${paper} --frames ${cli_out}/frames --frame-every 1000 --size 160x100)
  cli_test_path(bad_size 2 "size 10x10 is out of range: each side must be 16 to 8192 px" ABSENT ${cli_out}/bad_size
                  $<TARGET_FILE:formation> run ${paper} --frames ${cli_out}/bad_size --size 10x10)
  cli_test_path(bad_size_text 2 "size 'big' is not WIDTHxHEIGHT" ABSENT ${cli_out}/bad_size_text
                  $<TARGET_FILE:formation> run ${paper} --frames ${cli_out}/bad_size_text --size big)
  cli_test_path(heatmap_unknown 2 "no robot named 'nobody'.*the leader is 'leader'" ABSENT ${cli_out}/heatmap_unknown
                  $<TARGET_FILE:formation> run ${paper} --frames ${cli_out}/heatmap_unknown --heatmap nobody)
  cli_test_path(gallium_driver 4 "renderer error: GALLIUM_DRIVER='bogus' is not a driver OSMesa can render with" ABSENT ${cli_out}/gallium
                  ${CMAKE_COMMAND} -E env GALLIUM_DRIVER=bogus
                  $<TARGET_FILE:formation> run ${paper} --frames ${cli_out}/gallium)
  cli_test_path(video_without_ffmpeg 4 "--video needs ffmpeg, which is not on PATH" ABSENT ${cli_out}/novideo.mp4
                  ${CMAKE_COMMAND} -E env PATH=/nonexistent
                  $<TARGET_FILE:formation> run ${paper} --video ${cli_out}/novideo.mp4)
  # An ffmpeg that starts, then cannot write (as on a full disk): an output error, exit 2.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/failing_ffmpeg/ffmpeg
       "#!/bin/sh\ncat > /dev/null\necho 'av_interleaved_write_frame(): No space left on device' >&2\nexit 1\n")
  file(CHMOD ${CMAKE_CURRENT_BINARY_DIR}/failing_ffmpeg/ffmpeg PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
       GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  cli_test_path(video_disk_full 2 "ffmpeg failed to write .*full.mp4" ABSENT ${cli_out}/full.mp4
                ${CMAKE_COMMAND} -E env PATH=${CMAKE_CURRENT_BINARY_DIR}/failing_ffmpeg:/usr/bin:/bin
                $<TARGET_FILE:formation> run ${paper} --video ${cli_out}/full.mp4 --frame-every 1000 --size 64x64)
  # Issue 11, item 3: the video fails after the run, and --out, which would be complete,
  # is not left behind either (nor are the frames).
  cli_test_path(video_disk_full_keeps_no_out 2 "ffmpeg failed to write .*full2.mp4" ABSENT ${cli_out}/full_out
                ${CMAKE_COMMAND} -E env PATH=${CMAKE_CURRENT_BINARY_DIR}/failing_ffmpeg:/usr/bin:/bin
                $<TARGET_FILE:formation> run ${paper} --out ${cli_out}/full_out --frames ${cli_out}/full_out/frames
                --video ${cli_out}/full2.mp4 --frame-every 1000 --size 64x64)
  cli_test_path(figure 0 "wrote .*figure.png \\(320x200\\)" PRESENT ${cli_out}/figure.png
                  $<TARGET_FILE:formation> figure ${paper} -o ${cli_out}/figure.png --size 320x200 --at 0,50)
  cli_test_path(figure_bad_time 2 "figure time 500.* s is outside the run \\(0 to 150" ABSENT ${cli_out}/late.png
                  $<TARGET_FILE:formation> figure ${paper} -o ${cli_out}/late.png --at 0,500)
  cli_test_path(interrupted_frames 130 "interrupted: stopped at step" ABSENT ${cli_out}/interrupted/frames
                timeout --preserve-status -s INT 1 $<TARGET_FILE:formation> run ${CMAKE_CURRENT_SOURCE_DIR}/data/long.yaml
                --frames ${cli_out}/interrupted/frames --frame-every 10 --size 64x64)
  cli_test_path(figure_bad_view 2 "view must be x0,y0,x1,y1 in metres with x0 < x1" ABSENT ${cli_out}/view.png
                $<TARGET_FILE:formation> figure ${paper} -o ${cli_out}/view.png --viewport 10,0,5,20)
  cli_test(figure_not_png 2 "figure writes PNG; name the file [*].png, not 'paper.pdf'" figure ${paper} -o paper.pdf)
  cli_test(heatmap_not_apf 2 "--heatmap draws the apf potential U.*controller 'consensus' has no potential"
           run ${PROJECT_SOURCE_DIR}/worlds/compare/consensus.yaml --frames ${cli_out}/heat_consensus --heatmap leader)
  cli_test(picture_option_alone 2 "--heatmap: draws nothing without --frames DIR or --video FILE"
           run ${paper} --heatmap leader)
  foreach(binary formation_draw formation_render_tests)
    add_test(NAME render.no_libgl.${binary}
             COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/no_libgl.cmake -- $<TARGET_FILE:${binary}>)
  endforeach()
  cli_test_path(draw_module_missing 4 "renderer error: the drawing module cannot be loaded; looked for /nonexistent/formation_draw.so"
                ABSENT ${cli_out}/nodraw.png
                ${CMAKE_COMMAND} -E env FORMATION_DRAW_MODULE=/nonexistent/formation_draw.so
                $<TARGET_FILE:formation> figure ${paper} -o ${cli_out}/nodraw.png)
  # Issue 11, item 13: a headless command maps no GL library (the dynamic loader's
  # LD_DEBUG=libs report names none); a drawing one does, which shows the check sees it.
  set(osmesa_init "calling init: [^ ]*libOSMesa")
  add_test(NAME cli.headless_maps_no_gl
           COMMAND ${CMAKE_COMMAND} -DEXPECTED=0 "-DREGEX=calling init" "-DFORBID=${osmesa_init}"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${EXPECT_EXIT} -- ${CMAKE_COMMAND} -E env LD_DEBUG=libs
                   $<TARGET_FILE:formation> run ${paper} --set time.duration=1 --set expect=null --out ${cli_out}/headless --force -q)
  add_test(NAME cli.drawing_maps_gl
           COMMAND ${CMAKE_COMMAND} -DEXPECTED=0 "-DREGEX=${osmesa_init}" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${EXPECT_EXIT} -- ${CMAKE_COMMAND} -E env LD_DEBUG=libs
                   $<TARGET_FILE:formation> figure ${paper} --set time.duration=1 --set expect=null -o ${cli_out}/mapped.png --force -q)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/existing.png "not a picture of ours\n")
  cli_test(figure_exists 2 "existing.png: exists; pass --force" figure ${paper} -o ${CMAKE_CURRENT_BINARY_DIR}/existing.png)
endif()

# Every shipped world with an expect block is a test of itself: world.NAME, or
# world.FOLDER.NAME for worlds/compare/ and worlds/strategies/.
file(GLOB shipped_worlds CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/worlds/*.yaml ${PROJECT_SOURCE_DIR}/worlds/*/*.yaml
     ${PROJECT_SOURCE_DIR}/worlds/*/*/*.yaml)
foreach(world ${shipped_worlds})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${world})
  file(READ ${world} text)
  if(text MATCHES "\nexpect:")
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/worlds ${world})
    string(REGEX REPLACE "\\.yaml$" "" rel ${rel})
    string(REPLACE "/" "." rel ${rel})
    add_test(NAME world.${rel} COMMAND formation check ${world})
  endif()
endforeach()

# compare: the table, and its files written together.
set(compare_out ${CMAKE_CURRENT_BINARY_DIR}/compare_out)
file(REMOVE_RECURSE ${compare_out})
add_test(NAME cli.compare
         COMMAND ${CMAKE_COMMAND} -DEXPECTED=0
                 "-DREGEX=world +controller +reached_goal.*consensus +consensus +true.*wrote .*compare.csv"
                 -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -DPRESENT=${compare_out}/compare.csv -P ${EXPECT_EXIT}
                 -- $<TARGET_FILE:formation> compare ${PROJECT_SOURCE_DIR}/worlds/compare/consensus.yaml
                 ${PROJECT_SOURCE_DIR}/worlds/compare/apf.yaml --out ${compare_out} --force)
add_test(NAME cli.compare_files
         COMMAND ${CMAKE_COMMAND} -DOUT=${compare_out} -DRENDERER=${FORMATION_BUILD_RENDERER}
                 -DFORMATION=$<TARGET_FILE:formation> -DWORLDS=${PROJECT_SOURCE_DIR}/worlds -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_files.cmake)
set_tests_properties(cli.compare_files PROPERTIES DEPENDS cli.compare)
cli_test(compare_bad_world 2 "unknown_key.yaml:7:3: error: unknown key 'alpah'"
         compare ${PROJECT_SOURCE_DIR}/worlds/compare/apf.yaml ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown_key.yaml)
cli_test(compare_expect_fails 1 "expect_fail +apf .*false *$"
         compare ${CMAKE_CURRENT_SOURCE_DIR}/data/expect_fail.yaml)
cli_test(key_for_another_type 2 "wrong_key.yaml:5:3: error: controller.robot_attraction is not used by controller type 'leader_follower'"
         validate ${CMAKE_CURRENT_SOURCE_DIR}/data/wrong_key.yaml)
# The printed summary names the models that ran.
cli_test(summary_names_the_models 0 "robots +6 differential_drive \\(limits bound in [0-9]+ robot-steps\\)"
         run ${PROJECT_SOURCE_DIR}/worlds/compare/robots/leader_follower.yaml)
# Wheels that saturate: the curvature scale keeps is lost with clip, which arrives later.
cli_test(wheels_clip_is_slower 1 "expected the leader at the goal by t=4.2 s, but it arrived at t=5.41 s"
         check ${PROJECT_SOURCE_DIR}/worlds/robots/wheels_scale.yaml --set robot_defaults.model.wheel_saturation=clip)
cli_test(help_lists_compare 0 "compare.*Run several worlds" --help)

# The renderer's tests, in an executable of their own: the core tests above never need OpenGL.
if(FORMATION_BUILD_RENDERER)
  add_executable(formation_render_tests
    render/gl_context_test.cpp
    render/layout_test.cpp
    render/png_test.cpp
    render/renderer_test.cpp
    render/frame_sequence_test.cpp
    render/record_test.cpp
    render/chart_test.cpp
    render/framing_test.cpp
    temp_name_spy.cpp
  )
  target_link_libraries(formation_render_tests PRIVATE formation_render GTest::gmock GTest::gtest_main)
  # The internal headers (gl.hpp, layout.hpp) and OSMesa's, for the context tests.
  target_include_directories(formation_render_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/src)
  target_link_libraries(formation_render_tests PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(formation_render_tests PRIVATE
    FORMATION_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/render/golden"
    FORMATION_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
  target_compile_options(formation_render_tests PRIVATE -Wall -Wextra)
  gtest_discover_tests(formation_render_tests DISCOVERY_TIMEOUT 60)
endif()

# The safety worlds' plug-in (examples/safety/traffic.cpp), built where the worlds' comments say.
add_library(traffic MODULE ${PROJECT_SOURCE_DIR}/examples/safety/traffic.cpp)
target_link_libraries(traffic PRIVATE formation_core)
set_target_properties(traffic PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples/safety)
# The safety worlds with crossing traffic (docs/safety.md): under each filter no contact;
# without one (the negative control) contacts.
foreach(world circle crossing)
  set(_w ${PROJECT_SOURCE_DIR}/examples/safety/${world}.yaml)
  cli_test(safety_${world}_none 1 "expected collision_free, but [0-9]+ contact" check ${_w} --plugin $<TARGET_FILE:traffic>
           --set safety.type=none)
  cli_test(safety_${world}_cbf 0 "PASS .*no contact" check ${_w} --plugin $<TARGET_FILE:traffic> --set safety.type=cbf)
  cli_test(safety_${world}_orca 0 "PASS .*no contact" check ${_w} --plugin $<TARGET_FILE:traffic> --set safety.type=orca)
endforeach()
cli_test(safety_deadlock_none 1 "expected collision_free, but 1 contact.*'leader' and 'pillar'"
         check ${PROJECT_SOURCE_DIR}/worlds/safety/deadlock_cbf.yaml --set safety.type=none)
# The six strategies under cbf: every compare world still meets its expect block, and the
# table shows the filter's columns.
cli_test(compare_cbf 0 "safety_interventions +safety_infeasible +expect_passed.*leader_follower +leader_follower +true.*[0-9]+ +0 +true"
         compare ${PROJECT_SOURCE_DIR}/worlds/compare/apf.yaml ${PROJECT_SOURCE_DIR}/worlds/compare/leader_follower.yaml
         ${PROJECT_SOURCE_DIR}/worlds/compare/virtual_structure.yaml ${PROJECT_SOURCE_DIR}/worlds/compare/consensus.yaml
         ${PROJECT_SOURCE_DIR}/worlds/compare/distance.yaml ${PROJECT_SOURCE_DIR}/worlds/compare/behavior.yaml
         --set safety.type=cbf)
# A safety filter on robot models: GRITSbots (differential drive), filtered at their control points.
cli_test(safety_on_differential_drive 0 "PASS .*leader_follower, 9000 steps, no contact"
         check ${PROJECT_SOURCE_DIR}/worlds/compare/robots/leader_follower.yaml --set safety.type=cbf)
# The repository explains itself: no tracked file names a path outside it (the
# specifications a session worked from are not shipped; docs/ says it in its own words).
add_test(NAME repo.no_path_outside
         COMMAND sh -c "cd '${PROJECT_SOURCE_DIR}' && if git ls-files -z | xargs -0 grep -lE '[.][.]/sha''red/' 2>/dev/null; then echo 'FAIL: these files name a path outside the repository'; exit 1; else echo 'PASS: no path outside the repository'; fi")
set_tests_properties(repo.no_path_outside PROPERTIES PASS_REGULAR_EXPRESSION "PASS:")

# The docs cannot rot (docs_test.cpp checks docs/worlds.md and the YAML blocks):
# docs/cli.md against every subcommand's --help, both ways, and every block of README.md
# and docs/ marked <!-- runnable --> run in a temporary folder. Each has a negative
# control: a page with one option dropped and one invented, and a runnable block that fails.
if(FORMATION_BUILD_RENDERER)
  add_test(NAME docs.cli_options
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_docs.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}/docs/cli.md)
  set_tests_properties(docs.cli_options PROPERTIES PASS_REGULAR_EXPRESSION "PASS: 9 subcommands")
  add_test(NAME docs.cli_options_negative
           COMMAND ${CMAKE_COMMAND} -DEXPECTED=1
                   "-DREGEX=--titel is in the page.s table for plot but not in formation plot --help.*--no-space-check is in formation run --help but not in"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${EXPECT_EXIT} -- sh -c
                   "sed -e '/no-space-check/d' -e 's/`--title TEXT` | title above the first/`--titel TEXT` | title above the first/' '${PROJECT_SOURCE_DIR}/docs/cli.md' > cli_mutated.md && '${CMAKE_CURRENT_SOURCE_DIR}/cli_docs.sh' '$<TARGET_FILE:formation>' cli_mutated.md")
  file(GLOB _doc_pages ${PROJECT_SOURCE_DIR}/docs/*.md)
  add_test(NAME docs.commands
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:formation>
                   ${PROJECT_SOURCE_DIR}/README.md ${_doc_pages})
  add_test(NAME docs.commands_negative
           COMMAND ${CMAKE_COMMAND} -DEXPECTED=1 "-DREGEX=failing_runnable.md:4: error: a runnable block failed.*no_such_world"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${EXPECT_EXIT} --
                   ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:formation>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/docs/failing_runnable.md)
endif()

# formation plot: the charts hold what the run's CSV files hold (a line per series, every
# recorded state a point), and a quantity a run did not measure is refused by name.
if(FORMATION_BUILD_RENDERER)
  cli_test_path(plot 0 "wrote .*series.png \\(1280x800\\): shape_error \\(1 line, 1501 points\\); clearance \\(2 lines, 3002 points\\)"
           PRESENT ${CMAKE_CURRENT_BINARY_DIR}/plot_run/series.png sh -c "rm -rf plot_run && $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/compare/consensus.yaml --out plot_run --quiet && $<TARGET_FILE:formation> plot plot_run -o plot_run/series.png")
  cli_test_path(plot_speed_per_robot 0 "speed \\(4 lines, 6004 points\\)" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/plot_speed/speed.png
           sh -c "rm -rf plot_speed && $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/compare/consensus.yaml --out plot_speed --quiet && $<TARGET_FILE:formation> plot plot_speed --y speed -o plot_speed/speed.png")
  cli_test_path(plot_no_shape 2 "formation.csv: not there: the world has no formation block"
           ABSENT ${CMAKE_CURRENT_BINARY_DIR}/plot_paper/x.png sh -c "rm -rf plot_paper && $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --out plot_paper --quiet --set time.duration=1 --set expect=null && $<TARGET_FILE:formation> plot plot_paper --y shape_error -o plot_paper/x.png")
  cli_test(plot_unknown 2 "no quantity 'bogus' \\(known: shape_error, tracking_error, clearance, speed" plot . --y bogus -o x.png)
  cli_test(plot_not_a_run 2 "(trajectory|formation|clearances).csv: cannot read it" plot ${PROJECT_SOURCE_DIR}/docs -o x.png)
  cli_test_path(figure_viewport_arena 0 "wrote .*arena.png" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/cli_out/arena.png
                $<TARGET_FILE:formation> figure ${PROJECT_SOURCE_DIR}/worlds/paper.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/arena.png --viewport arena --size 320x200)
  # The viewport's old name keeps working for one release, with a note naming --viewport.
  cli_test_path(figure_view_arena 0 "wrote .*arena_old.png.*note: the viewport option is now --viewport; --view arena keeps working"
                PRESENT ${CMAKE_CURRENT_BINARY_DIR}/cli_out/arena_old.png
                $<TARGET_FILE:formation> figure ${PROJECT_SOURCE_DIR}/worlds/paper.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/arena_old.png --view arena --size 320x200)
  cli_test(figure_view_and_viewport 2 "--view: give the viewport once, as --viewport"
           figure ${PROJECT_SOURCE_DIR}/worlds/paper.yaml -o v.png --view arena --viewport arena)
  cli_test_path(run_frames_viewport 0 "paper" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/cli_out/viewport_frames/frame_000000.png
                $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --set time.duration=0.1 --set expect=null
                --frames ${CMAKE_CURRENT_BINARY_DIR}/cli_out/viewport_frames --viewport 0,0,40,40 --size 64x64 --force)
  cli_test(figure_view_bad_word 2 "--view: must be 'arena' or X0,Y0,X1,Y1 in metres, got 'whole'"
           figure ${PROJECT_SOURCE_DIR}/worlds/paper.yaml -o v.png --view whole)
endif()

# formation view's page in a real browser (tests/view/view_test.mjs): Debian's Chromium,
# headless, driven by playwright-core, which scripts/setup-browser-tests.sh installs with
# Chromium. Without them the test reports itself skipped (exit 77); .ci/run sets
# FORMATION_REQUIRE_BROWSER=1, which makes their absence a failure.
find_program(FORMATION_NODE NAMES node nodejs)
if(FORMATION_NODE)
  add_test(NAME view.browser
           COMMAND ${FORMATION_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view/view_test.mjs $<TARGET_FILE:formation>
                   ${PROJECT_SOURCE_DIR}/worlds ${CMAKE_CURRENT_BINARY_DIR}/view_test)
else()
  add_test(NAME view.browser
           COMMAND sh -c "if [ \"$FORMATION_REQUIRE_BROWSER\" = 1 ]; then echo 'FAIL: no node'; exit 1; fi; echo 'SKIP: no node'; exit 77")
endif()
set_tests_properties(view.browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
# MCAP logs read by @mcap/core, validated against Foxglove's published schemas (tests/mcap/).
if(FORMATION_NODE)
  add_test(NAME mcap.reader
           COMMAND ${FORMATION_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mcap/mcap_test.mjs $<TARGET_FILE:formation>
                   ${PROJECT_SOURCE_DIR}/worlds ${CMAKE_CURRENT_BINARY_DIR}/mcap_test)
else()
  add_test(NAME mcap.reader
           COMMAND sh -c "if [ \"$FORMATION_REQUIRE_BROWSER\" = 1 ]; then echo 'FAIL: no node'; exit 1; fi; echo 'SKIP: no node'; exit 77")
endif()
set_tests_properties(mcap.reader PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 FAIL_REGULAR_EXPRESSION "FAIL")
# export and run --mcap from the command line: their errors.
if(FORMATION_BUILD_RENDERER)
  add_test(NAME docs.readme_summary
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/readme_summary.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/readme_summary)
  set_tests_properties(docs.readme_summary PROPERTIES PASS_REGULAR_EXPRESSION "PASS: README" FAIL_REGULAR_EXPRESSION "FAIL:"
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
add_test(NAME docs.sensing_numbers
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/docs_sensing_numbers.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/docs_sensing_numbers)
set_tests_properties(docs.sensing_numbers PROPERTIES PASS_REGULAR_EXPRESSION "PASS: docs/sensing.md" FAIL_REGULAR_EXPRESSION "FAIL:")
if(FORMATION_BUILD_RENDERER)
  # plot's own help example: the paper's world has no formation block, so the default
  # draws what it has (before, it failed on the missing formation.csv).
  cli_test_path(plot_help_example 0 "wrote .*paper_series.png .*clearance \\(2 lines" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/plot_help/paper_series.png
                sh -c "rm -rf plot_help && $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --out plot_help/paper --quiet && $<TARGET_FILE:formation> plot plot_help/paper -o plot_help/paper_series.png")
endif()
# compare --view FILE.html: one page of the compared runs (README promises one per comparison).
cli_test_path(compare_view_page 0 "wrote .*compare_view.html \\(2 runs side by side\\)" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/compare_view.html
              $<TARGET_FILE:formation> compare ${PROJECT_SOURCE_DIR}/worlds/compare/apf.yaml ${PROJECT_SOURCE_DIR}/worlds/compare/consensus.yaml
              --view ${CMAKE_CURRENT_BINARY_DIR}/compare_view.html --force)
cli_test(compare_view_bad 2 "--view: must be FILE.html, 'arena' or X0,Y0,X1,Y1 in metres, got 'page.htm1'"
         compare ${PROJECT_SOURCE_DIR}/worlds/compare/apf.yaml --view page.htm1)
# A map_server map file given as a world says what it is and how to use it.
cli_test(check_map_file 2 "warehouse.yaml:[0-9]+:1: error: this is a ROS map_server map file .image, resolution, origin., not a world: name it in a world's map key, .map: .*worlds/maps/warehouse.yaml."
         check ${PROJECT_SOURCE_DIR}/worlds/maps/warehouse.yaml)
cli_test(run_map_file 2 "this is a ROS map_server map file" run ${PROJECT_SOURCE_DIR}/worlds/maps/warehouse.yaml)
cli_test(validate_map_file 2 "this is a ROS map_server map file" validate ${PROJECT_SOURCE_DIR}/worlds/maps/warehouse.yaml)
cli_test(export_not_mcap 2 "export writes MCAP; name the file [*].mcap, not 'x.bag'" export ${PROJECT_SOURCE_DIR}/docs -o x.bag)
cli_test(export_not_a_run 2 "trajectory.csv: cannot read it|world.json: cannot read it" export ${PROJECT_SOURCE_DIR}/docs -o x.mcap)
cli_test(run_mcap_every_alone 2 "--mcap-every: goes with --mcap FILE.mcap" run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --mcap-every 2)

# formation view from the command line: the page's size and what it says, bad input.
cli_test_path(view 0 "wrote .*paper.html \\(0.[0-9]+ MB\\): 1 run, 1501 of 1501 states" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/view_cli/paper.html
              sh -c "rm -rf view_cli && $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --out view_cli/paper --quiet && $<TARGET_FILE:formation> view view_cli/paper -o view_cli/paper.html")
cli_test_path(view_decimated 0 "1 run, [0-9]+ of 1501 states \\(1 in [0-9]+ kept to fit --max-size 0.12 MB\\)" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/view_cli2/small.html
              sh -c "rm -rf view_cli2 && $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --out view_cli2/paper --quiet && $<TARGET_FILE:formation> view view_cli2/paper -o view_cli2/small.html --max-size 0.12 && test $(stat -c %s view_cli2/small.html) -le 120000")
cli_test_path(run_view 0 "view +.*run_view.html" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/run_view.html
              $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/faults/moving_obstacle.yaml --view ${CMAKE_CURRENT_BINARY_DIR}/run_view.html --force)
# The audit's hostile inputs: each refused at its place, quickly, writing nothing.
add_test(NAME cli.hostile_inputs
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hostile_inputs.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}/worlds
                 ${CMAKE_CURRENT_BINARY_DIR}/hostile_inputs)
set_tests_properties(cli.hostile_inputs PROPERTIES PASS_REGULAR_EXPRESSION "PASS: every hostile input"
                     FAIL_REGULAR_EXPRESSION "FAIL:" TIMEOUT 300)
# Names holding </script> or <!-- stay inside the page's JSON (no browser needed).
add_test(NAME cli.view_hostile_names
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/view_hostile_names.sh $<TARGET_FILE:formation>
                 ${CMAKE_CURRENT_BINARY_DIR}/view_hostile_names)
set_tests_properties(cli.view_hostile_names PROPERTIES PASS_REGULAR_EXPRESSION "PASS: hostile names"
                     FAIL_REGULAR_EXPRESSION "FAIL:")
cli_test(view_not_a_run 2 "trajectory.csv: cannot read it|world.json: cannot read it" view ${PROJECT_SOURCE_DIR}/docs -o x.html)
cli_test(view_not_html 2 "view writes HTML; name the file [*].html, not 'x.png'" view . -o x.png)
cli_test(run_view_bad 2 "--view: must be FILE.html, 'arena' or X0,Y0,X1,Y1 in metres, got 'page.htm1'"
         run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --view page.htm1)
if(FORMATION_BUILD_RENDERER)
  # A world without obstacles has no robot-obstacle gap (empty fields): one line, not an error.
  cli_test_path(plot_no_obstacles 0 "clearance \\(1 line, 1201 points\\)" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/plot_open/c.png
                sh -c "rm -rf plot_open && $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/open_field.yaml --out plot_open --quiet && $<TARGET_FILE:formation> plot plot_open --y clearance -o plot_open/c.png")
endif()
if(FORMATION_BUILD_RENDERER)
  # compare.png for worlds with no shape and no pair of bodies: no chart row, not an error.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/lone.yaml
       "time: {duration: 2}\ngoal: {position: [5, 0]}\nrobots:\n  - {name: a, position: [0, 0], leader: true}\n")
  cli_test_path(compare_no_pairs 0 "wrote .*compare.csv, compare.md, compare.png" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/lone_out/compare.png
                $<TARGET_FILE:formation> compare ${CMAKE_CURRENT_BINARY_DIR}/lone.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/lone_out --force --size 320x200)
endif()
# The same run gives the same page, byte for byte (summary.json's wall-clock figures stay out).
cli_test_path(view_deterministic 0 "same page" PRESENT ${CMAKE_CURRENT_BINARY_DIR}/view_same/b.html
              sh -c "rm -rf view_same && $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --out view_same/a/run --quiet && $<TARGET_FILE:formation> run ${PROJECT_SOURCE_DIR}/worlds/paper.yaml --out view_same/b/run --quiet && $<TARGET_FILE:formation> view view_same/a/run -o view_same/a.html --quiet && $<TARGET_FILE:formation> view view_same/b/run -o view_same/b.html --quiet && cmp view_same/a.html view_same/b.html && echo same page")

# The loader's warnings (docs/cli.md "Warnings"): slots closer than the robots' discs
# allow are warned at the formation's line by validate, run and check; -q silences them,
# and a wedge with room (0.15 m) is not warned.
function(cli_test_forbid name code regex forbid)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECTED=${code} "-DREGEX=${regex}" "-DFORBID=${forbid}"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${EXPECT_EXIT} -- $<TARGET_FILE:formation> ${ARGN})
endfunction()
set(tight ${PROJECT_SOURCE_DIR}/worlds/lab/tight_wedge.yaml)
set(tight_warning "tight_wedge.yaml:16:12: warning: formation: the slots of 'leader' and 'g1' are 0.198 m apart, closer than their discs allow .* spacing 0.149 m or more")
cli_test(warn_tight_validate 0 "${tight_warning}" validate ${tight})
cli_test(warn_tight_run 0 "${tight_warning}" run ${tight})
cli_test(warn_tight_check 0 "${tight_warning}" check ${tight})
cli_test_forbid(warn_tight_run_quiet 0 ".*" "warning" run -q ${tight})
cli_test_forbid(warn_tight_validate_quiet 0 "OK " "warning" validate -q ${tight})
cli_test_forbid(warn_tight_check_quiet 0 "PASS " "warning" check -q ${tight})
cli_test_forbid(warn_roomy_wedge 0 "OK " "warning" validate ${tight} --set formation.spacing=0.15)

# Counts print whole in compare's table (11509 robot-steps, never 1.151e+04).
cli_test_forbid(compare_counts_whole 0 "safety_interventions.* 11509 " "e\\+0" compare ${PROJECT_SOURCE_DIR}/worlds/safety/deadlock_cbf.yaml --set time.duration=120)
add_test(NAME docs.run_numbers
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/docs_run_numbers.sh $<TARGET_FILE:formation> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/docs_run_numbers)
set_tests_properties(docs.run_numbers PROPERTIES PASS_REGULAR_EXPRESSION "PASS: the pages")
# The layer rules, read from the include lines, each shown to fail on a planted include.
add_test(NAME layers.includes COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/layers.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/layers_work)
set_tests_properties(layers.includes PROPERTIES PASS_REGULAR_EXPRESSION "PASS: every layer rule")
