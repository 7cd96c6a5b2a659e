# Tests of sectan::diagnosis (label `diagnosis`); the blind suite also carries label `blind`.
sectan_add_test(test_diagnosis_input SOURCES test_input.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_simulate SOURCES test_simulate.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_noise_fit SOURCES test_noise_fit.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_end_to_end SOURCES test_diagnose.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_pipeline SOURCES test_pipeline.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_honesty SOURCES test_honesty.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_screen SOURCES test_screen.cpp LIBRARIES sectan::diagnosis LABELS diagnosis TIMEOUT 900)
sectan_add_test(test_diagnosis_decimate SOURCES test_decimate.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_output SOURCES test_output.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_derive SOURCES test_derive.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_model_out SOURCES test_model_out.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
# The coverage campaign (30 seeded cases x 199 refits) is its own test, label `campaign`: a
# statistical check, not a code path the other cases miss, so the asan preset leaves it out.
sectan_add_test(test_diagnosis_bootstrap SOURCES test_bootstrap.cpp LIBRARIES sectan::diagnosis LABELS diagnosis
    ARGS "~[coverage]")
add_test(NAME test_diagnosis_bootstrap_coverage COMMAND test_diagnosis_bootstrap --warn NoAssertions "[coverage]")
set_tests_properties(test_diagnosis_bootstrap_coverage PROPERTIES LABELS "diagnosis;campaign" TIMEOUT 900)
sectan_add_test(test_diagnosis_discrepancy SOURCES test_discrepancy.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_maneuvering SOURCES test_maneuvering.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_select SOURCES test_select.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_blind SOURCES test_blind.cpp LIBRARIES sectan::diagnosis
    LABELS diagnosis blind TIMEOUT 1200)
set_tests_properties(test_diagnosis_blind PROPERTIES
    ENVIRONMENT "SECTAN_BLIND_REPORT=${CMAKE_CURRENT_BINARY_DIR}/blind_scores.md")

# The command-line tools: exit codes and one-line errors on bad input.
if(TARGET sectan-diagnose AND TARGET sectan-synth)
    set(_cli "${CMAKE_CURRENT_SOURCE_DIR}/cli_check.cmake")
    set(_data "${CMAKE_CURRENT_SOURCE_DIR}/data")
    set(_w "${CMAKE_CURRENT_BINARY_DIR}/cli")
    file(MAKE_DIRECTORY "${_w}")
    function(diagnosis_cli name expect_rc expect_regex)
        string(REPLACE ";" "|" _cmd "${ARGN}") # add_test would split a ;-list
        add_test(NAME ${name} COMMAND ${CMAKE_COMMAND}
            -DEXPECT_RC=${expect_rc} "-DEXPECT=${expect_regex}" -DWORK=${_w}
            "-DCMD=${_cmd}" -P "${_cli}")
        set_tests_properties(${name} PROPERTIES LABELS diagnosis)
    endfunction()
    set(_diag $<TARGET_FILE:sectan-diagnose>)
    set(_synth $<TARGET_FILE:sectan-synth>)
    diagnosis_cli(diagnosis_cli_synth 0 "^$" ${_synth} --out ${_w}/lag.csv --model-out ${_w}/model.json
        --effect engine_lag:tau=15 --samples 1200 --seed 5)
    diagnosis_cli(diagnosis_cli_run 0 "verdict: explained by engine_lag" ${_diag} --data ${_w}/lag.csv
        --model ${_w}/model.json --out ${_w}/lag.json --jobs 2)
    set_tests_properties(diagnosis_cli_run PROPERTIES DEPENDS diagnosis_cli_synth)
    diagnosis_cli(diagnosis_cli_bootstrap 0 "bootstrap \\(whole runs, 20 of 20 resamples refitted, seed 3\\)" ${_diag}
        --data ${_w}/lag.csv --model ${_w}/model.json --out ${_w}/lag_boot.json --jobs 2 --quiet --bootstrap 20 --seed 3)
    set_tests_properties(diagnosis_cli_bootstrap PROPERTIES DEPENDS diagnosis_cli_synth)
    # The structure search (pipeline/select.hpp): the path in the summary; --max-terms checked.
    diagnosis_cli(diagnosis_cli_structure_path 0
        "verdict: explained by engine_lag.*structure path \\(held-out RMS.*  1 engine_lag +[0-9.e-]+ \\+- [0-9.e-]+ +[-0-9.]+  chosen"
        ${_diag} --data ${_w}/lag.csv --model ${_w}/model.json --out ${_w}/lag_path.json --jobs 2 --max-terms 3)
    set_tests_properties(diagnosis_cli_structure_path PROPERTIES DEPENDS diagnosis_cli_synth)
    diagnosis_cli(diagnosis_cli_max_terms_range 1 "sectan-diagnose: error: --max-terms 0: must be 1 to 8" ${_diag}
        --data ${_w}/lag.csv --model ${_w}/model.json --out ${_w}/x.json --max-terms 0)
    diagnosis_cli(diagnosis_cli_empty 1 "error: .*empty.csv:1:1: empty file" ${_diag} --data ${_data}/empty.csv
        --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_missing_column 1 "missing_speed.csv:1:1: missing required column 'speed'" ${_diag}
        --data ${_data}/missing_speed.csv --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_bad_cell 1 "bad_cell.csv:5:5: column 'thrust': 'abc' is not a finite number"
        ${_diag} --data ${_data}/bad_cell.csv --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_duplicate_t 1 "duplicate_t.csv:5:3: duplicate timestamp t = 2" ${_diag}
        --data ${_data}/duplicate_t.csv --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_short_run 1 "short_run.csv:.*run 'b' has 3 samples" ${_diag}
        --data ${_data}/short_run.csv --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_bad_mass 1 "bad_mass.json: mass = -1 must be positive" ${_diag}
        --data ${_data}/short_run.csv --model ${_data}/bad_mass.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_missing_field 1 "missing_field.json: missing field 'thrust_factor'" ${_diag}
        --data ${_data}/short_run.csv --model ${_data}/missing_field.json --out ${_w}/x.json)
    # Real-world data (issue 14): refused before any work with run, time and what to do.
    diagnosis_cli(diagnosis_cli_astern 1
        "error: .*astern.csv: run 'a' has negative speed -0.5 m/s at t = 7 s: astern data needs a signed resistance"
        ${_diag} --data ${_data}/astern.csv --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_negative_thrust 1
        "error: .*negative_thrust.csv: run 'a' has negative thrust -500 N at t = 15 s: astern thrust \\(crash stop\\)"
        ${_diag} --data ${_data}/negative_thrust.csv --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_constant_speed 1
        "error: .*constant_speed.csv: run 'a' has speed 5 m/s in all 12 samples: nothing to fit"
        ${_diag} --data ${_data}/constant_speed.csv --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_min_samples 1
        "error: .*short_runs.csv: the longest run \\('a'\\) has 10 samples; the noise estimate needs 61 in at least one run"
        ${_diag} --data ${_data}/short_runs.csv --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_semicolon 1 "error: .*semicolon.csv:1:1: the header looks like ';'-separated: "
        ${_diag} --data ${_data}/semicolon.csv --model ${_data}/model.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_bad_quote 1 "error: .*bad_quote.csv:5:5: malformed quoted field" ${_diag}
        --data ${_data}/bad_quote.csv --model ${_data}/model.json --out ${_w}/x.json)
    # A model off the data's scale (l = 0.5 with the l = 2 coefficient): not a finding, warned.
    # Here and in the two flag tests below --bootstrap 0: 200 refits of a model the test does not
    # look at were 95 % of its time (57 s against 3 s; the bootstrap's own tests are
    # diagnosis_cli_bootstrap and test_diagnosis_bootstrap).
    diagnosis_cli(diagnosis_cli_l_half 0
        "verdict: unexplained.*warning: measured speed up to [0-9.]+ m/s \\(run '[0-9]+'\\) is [0-9.e-]+ times the[ \n]+nominal model's terminal speed"
        ${_diag} --data ${_w}/lag.csv --model ${_data}/model_l05.json --out ${_w}/x.json --effects added_mass --bootstrap 0)
    # One dropout in the synthetic lag data: excluded and reported, same verdict; kept, refused.
    add_test(NAME diagnosis_cli_dropout_data COMMAND ${CMAKE_COMMAND} -DIN=${_w}/lag.csv -DOUT=${_w}/lag_dropout.csv
        -DLINE=1001 -DCOLUMN=4 -DVALUE=-999 -P "${CMAKE_CURRENT_SOURCE_DIR}/edit_csv.cmake")
    diagnosis_cli(diagnosis_cli_dropout 0 "verdict: explained by engine_lag.*excluded +run 1 +t +[0-9.]+ speed +-999 +spike or dropout"
        ${_diag} --data ${_w}/lag_dropout.csv --model ${_w}/model.json --out ${_w}/dropout.json --jobs 2)
    diagnosis_cli(diagnosis_cli_keep_outliers 1 "error: .*lag_dropout.csv: run '1' has negative speed -999 m/s at t = "
        ${_diag} --data ${_w}/lag_dropout.csv --model ${_w}/model.json --out ${_w}/x.json --keep-outliers)
    set_tests_properties(diagnosis_cli_l_half diagnosis_cli_dropout_data PROPERTIES DEPENDS diagnosis_cli_synth)
    set_tests_properties(diagnosis_cli_dropout_data PROPERTIES LABELS diagnosis)
    set_tests_properties(diagnosis_cli_dropout diagnosis_cli_keep_outliers PROPERTIES DEPENDS diagnosis_cli_dropout_data)
    diagnosis_cli(diagnosis_cli_unknown_effect 1 "unknown effect id 'warp'" ${_diag} --data ${_data}/short_run.csv
        --model ${_data}/model.json --out ${_w}/x.json --effects added_mass,warp)
    # Implausible fits are not findings: a truth beyond the catalogue's bound (k <= 20) is flagged,
    # and data off the model's scale (a model with 4x the resistance: terminal speed halved) is warned.
    diagnosis_cli(diagnosis_cli_synth_bound 0 "^$" ${_synth} --out ${_w}/bound.csv --effect added_mass:k=30
        --samples 1200 --seed 6)
    diagnosis_cli(diagnosis_cli_at_bound 0 "verdict: unexplained.  every fitted candidate has a parameter at its bound or with a degenerate covariance; not used \\(a parameter at its bound or with a degenerate covariance\\): added_mass \\(added_mass.k at_bound\\)"
        ${_diag} --data ${_w}/bound.csv --model ${_w}/model.json --out ${_w}/bound.json --effects added_mass --bootstrap 0)
    set_tests_properties(diagnosis_cli_at_bound PROPERTIES DEPENDS "diagnosis_cli_synth_bound;diagnosis_cli_synth")
    diagnosis_cli(diagnosis_cli_scale 0 "warning: measured speed up to [0-9.]+ m/s \\(run '[0-9]+'\\) is [0-9.]+ times the nominal model's terminal speed [0-9.]+ m/s at the largest thrust"
        ${_diag} --data ${_w}/lag.csv --model ${_data}/model_4d.json --out ${_w}/scale.json --effects resistance_scale)
    set_tests_properties(diagnosis_cli_scale PROPERTIES DEPENDS diagnosis_cli_synth)
    diagnosis_cli(diagnosis_cli_duplicate_key 1 "duplicate_key.json: key 'mass' appears twice in one object" ${_diag}
        --data ${_data}/short_run.csv --model ${_data}/duplicate_key.json --out ${_w}/x.json)
    # --priors (model/priors.hpp): bad files name the file and the key; a binding bound is flagged.
    diagnosis_cli(diagnosis_cli_priors_missing 1 "^sectan-diagnose: error: [^\n]*nosuch_priors.json: cannot open file\n$"
        ${_diag} --data ${_data}/short_run.csv --model ${_data}/model.json --out ${_w}/x.json --priors ${_data}/nosuch_priors.json)
    diagnosis_cli(diagnosis_cli_priors_bad_json 1 "priors_bad_json.json: invalid JSON \\(.*parse error at line 3, column 14"
        ${_diag} --data ${_data}/short_run.csv --model ${_data}/model.json --out ${_w}/x.json --priors ${_data}/priors_bad_json.json)
    diagnosis_cli(diagnosis_cli_priors_lower_upper 1 "priors_lower_upper.json: key 'engine_lag.tau': lower = 20 > upper = 5\n$"
        ${_diag} --data ${_data}/short_run.csv --model ${_data}/model.json --out ${_w}/x.json --priors ${_data}/priors_lower_upper.json)
    diagnosis_cli(diagnosis_cli_priors_fixed_outside 1 "priors_fixed_outside.json: key 'engine_lag.tau': fixed = 7 is outside \\[1, 5\\]\n$"
        ${_diag} --data ${_data}/short_run.csv --model ${_data}/model.json --out ${_w}/x.json --priors ${_data}/priors_fixed_outside.json)
    diagnosis_cli(diagnosis_cli_priors_wrong_type 1 "priors_wrong_type.json: key 'engine_lag.tau': 'upper' must be a finite number, got \"ten\"\n$"
        ${_diag} --data ${_data}/short_run.csv --model ${_data}/model.json --out ${_w}/x.json --priors ${_data}/priors_wrong_type.json)
    diagnosis_cli(diagnosis_cli_priors_unknown_key 1 "priors_unknown_key.json: key 'engine_lag.tau_x' is not a parameter of any candidate effect \\(known keys: engine_lag.tau, thrust_scale.eta\\)\n$"
        ${_diag} --data ${_w}/lag.csv --model ${_w}/model.json --out ${_w}/x.json --effects engine_lag,thrust_scale
        --priors ${_data}/priors_unknown_key.json)
    diagnosis_cli(diagnosis_cli_priors_effect_bound 1 "priors_fixed_effect_bound.json: key 'engine_lag.tau': fixed = -1 is outside the effect's bounds \\[0, inf\\]\n$"
        ${_diag} --data ${_w}/lag.csv --model ${_w}/model.json --out ${_w}/x.json --effects engine_lag
        --priors ${_data}/priors_fixed_effect_bound.json)
    diagnosis_cli(diagnosis_cli_priors_binding 0 "engine_lag.tau=5\\+-[^ ]* \\[at_bound\\].*prior bound: engine_lag: engine_lag.tau = 5 sits on its prior upper bound \\([^)]*priors_binding.json\\)"
        ${_diag} --data ${_w}/lag.csv --model ${_w}/model.json --out ${_w}/priors_binding.json --effects engine_lag
        --priors ${_data}/priors_binding.json --quiet --bootstrap 0)
    diagnosis_cli(diagnosis_cli_model_bad_draft 1 "model_bad_draft.json: draft = -0.5 must be positive\n$"
        ${_diag} --data ${_data}/short_run.csv --model ${_data}/model_bad_draft.json --out ${_w}/x.json)
    diagnosis_cli(diagnosis_cli_maneuvering_columns 1 "--maneuvering-columns: expected 3 column names \\(v,r,delta\\), got 2\n$"
        ${_diag} --data ${_data}/short_run.csv --model ${_data}/model.json --out ${_w}/x.json --maneuvering-columns v_b,r)
    set_tests_properties(diagnosis_cli_priors_unknown_key diagnosis_cli_priors_effect_bound diagnosis_cli_priors_binding
        PROPERTIES DEPENDS diagnosis_cli_synth)

    # Nothing lost (report/output.hpp): outputs checked before any work, written to a temporary
    # and renamed; KEEP = a file that must come out unchanged, ABSENT = one that must not appear.
    function(diagnosis_cli_files name)
        cmake_parse_arguments(PARSE_ARGV 1 a "" "RC;EXPECT;REJECT;KEEP;ABSENT" "CMD")
        string(REPLACE ";" "|" _cmd "${a_CMD}")
        add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=${a_RC} "-DEXPECT=${a_EXPECT}"
            "-DREJECT=${a_REJECT}" "-DKEEP=${a_KEEP}" "-DABSENT=${a_ABSENT}" -DWORK=${_w} "-DCMD=${_cmd}" -P "${_cli}")
        set_tests_properties(${name} PROPERTIES LABELS diagnosis FIXTURES_REQUIRED diagnosis_cli_safe)
    endfunction()
    add_test(NAME diagnosis_cli_safe_data COMMAND ${_synth} --out ${_w}/safe.csv --model-out ${_w}/safe_model.json
        --effect added_mass:k=0.3 --samples 600 --seed 7)
    set_tests_properties(diagnosis_cli_safe_data PROPERTIES LABELS diagnosis FIXTURES_SETUP diagnosis_cli_safe)
    set(_run ${_diag} --data ${_w}/safe.csv --model ${_w}/safe_model.json)
    diagnosis_cli_files(diagnosis_cli_out_is_data RC 1 EXPECT "error: --out \\./safe.csv: is the --data file"
        KEEP ${_w}/safe.csv CMD ${_run} --out ./safe.csv)
    diagnosis_cli_files(diagnosis_cli_out_is_model RC 1 EXPECT "error: --out safe_model.json: is the --model file"
        KEEP ${_w}/safe_model.json CMD ${_run} --out safe_model.json)
    diagnosis_cli_files(diagnosis_cli_html_is_out RC 1 EXPECT "error: --html .*/r1.json: is also the --out file"
        ABSENT ${_w}/r1.json CMD ${_run} --out r1.json --html ${_w}/./r1.json)
    diagnosis_cli_files(diagnosis_cli_synth_same_outputs RC 1
        EXPECT "sectan-synth: error: --model-out s.csv: is also the --out file" ABSENT ${_w}/s.csv
        CMD ${_synth} --out ${_w}/s.csv --model-out s.csv)
    diagnosis_cli_files(diagnosis_cli_synth_out_is_model RC 1
        EXPECT "sectan-synth: error: --out .*safe_model.json: is the --model file" KEEP ${_w}/safe_model.json
        CMD ${_synth} --model ${_w}/safe_model.json --out ${_w}/safe_model.json)
    diagnosis_cli_files(diagnosis_cli_no_folder RC 1
        EXPECT "error: --html .*/no_such_folder/r.html: folder '.*/no_such_folder' does not exist; create it"
        ABSENT ${_w}/fresh.json CMD ${_run} --out ${_w}/fresh.json --html ${_w}/no_such_folder/r.html)
    diagnosis_cli_files(diagnosis_cli_out_is_folder RC 1 EXPECT "error: --out .*: is a folder; name a file in it"
        CMD ${_run} --out ${_w})
    if(EXISTS /dev/full)
        diagnosis_cli_files(diagnosis_cli_dev_full RC 1
            EXPECT "error: /dev/full: write failed \\(No space left on device\\); no output file was replaced"
            CMD ${_run} --out /dev/full --quiet)
        diagnosis_cli_files(diagnosis_cli_keeps_old_report RC 1 EXPECT "error: /dev/full: write failed"
            KEEP ${_w}/old.json CMD ${_run} --out ${_w}/old.json --html /dev/full --quiet)
        diagnosis_cli_files(diagnosis_cli_synth_dev_full RC 1 EXPECT "sectan-synth: error: /dev/full: write failed"
            KEEP ${_w}/old_model.json CMD ${_synth} --out /dev/full --model-out ${_w}/old_model.json --samples 50)
    endif()

    # A typo in a channel name is an error before any work; a repeated id is one id.
    diagnosis_cli_files(diagnosis_cli_term_typo RC 1
        EXPECT "safe.csv: effect id 'force:nosuch' names column 'nosuch', which run '1' does not have \\(columns: heading, wind, thrust; and speed"
        CMD ${_run} --out ${_w}/x.json --effects added_mass,force:nosuch)
    diagnosis_cli_files(diagnosis_cli_channel_typo RC 1
        EXPECT "safe.csv: --channels names 'V', which is not a column of the data \\(it has no channel columns\\)"
        CMD ${_run} --out ${_w}/x.json --channels V)
    diagnosis_cli_files(diagnosis_cli_duplicate_ids RC 0 EXPECT "  added_mass +[0-9]"
        REJECT "  added_mass +[0-9].*  added_mass +[0-9]|force:heading\\^1"
        CMD ${_run} --out ${_w}/dup.json --effects added_mass,added_mass,force:heading^1,force:heading --quiet)

    # Progress: whole lines when stderr is not a terminal (here), none with --quiet; no glog lines.
    diagnosis_cli_files(diagnosis_cli_progress_lines RC 0 EXPECT "progress: 1/[0-9]+ fits, [0-9]+ s elapsed"
        REJECT "InitGoogleLogging" CMD ${_run} --out ${_w}/progress.json)
    diagnosis_cli_files(diagnosis_cli_quiet RC 0 EXPECT "^$" CMD ${_run} --out ${_w}/quiet.json --quiet)
    include("${CMAKE_CURRENT_SOURCE_DIR}/cli_derive_model_out.cmake")

    # The discrepancy (fit/discrepancy.hpp): a withheld hump leaves the verdict unexplained, the
    # summary gives the spline's size and where its band excludes zero; --no-discrepancy: no line.
    add_test(NAME diagnosis_cli_discrepancy_data COMMAND ${_synth} --out ${_w}/hump.csv --model-out
        ${_w}/hump_model.json --effect hump:amplitude=5e4,speed=7.5,width=0.8 --samples 1500 --seed 9)
    set_tests_properties(diagnosis_cli_discrepancy_data PROPERTIES LABELS diagnosis FIXTURES_SETUP diagnosis_cli_hump)
    set(_hump ${_diag} --data ${_w}/hump.csv --model ${_w}/hump_model.json --effects sensor_bias --quiet)
    diagnosis_cli(diagnosis_cli_discrepancy 0
        "verdict: unexplained.*discrepancy of the nominal model against speed: max \|D\| [0-9.e+]+ N at [0-9.]+ m/s \([0-9.]+% of the nominal resistance there\); band excludes zero on [0-9.]+% of"
        ${_hump} --out ${_w}/hump.json)
    diagnosis_cli_files(diagnosis_cli_no_discrepancy RC 0 EXPECT "verdict: unexplained" REJECT "discrepancy of the"
        CMD ${_hump} --out ${_w}/hump_off.json --no-discrepancy)
    set_tests_properties(diagnosis_cli_discrepancy diagnosis_cli_no_discrepancy PROPERTIES FIXTURES_REQUIRED diagnosis_cli_hump)
endif()

# The CSV reader's fuzz target (libFuzzer with clang; a replay driver otherwise).
add_subdirectory("${CMAKE_CURRENT_SOURCE_DIR}/../../fuzz" "${CMAKE_CURRENT_BINARY_DIR}/fuzz")
