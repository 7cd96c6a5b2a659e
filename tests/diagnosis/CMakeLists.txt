# Tests of sectan::diagnosis (label `diagnosis`); the blind suite also carries label `blind`.
sectan_add_test(test_diagnosis_input SOURCES test_input.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_simulate SOURCES test_simulate.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_noise_fit SOURCES test_noise_fit.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_end_to_end SOURCES test_diagnose.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_pipeline SOURCES test_pipeline.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
sectan_add_test(test_diagnosis_honesty SOURCES test_honesty.cpp LIBRARIES sectan::diagnosis LABELS diagnosis)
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
    diagnosis_cli(diagnosis_cli_unknown_effect 1 "unknown effect id 'warp'" ${_diag} --data ${_data}/short_run.csv
        --model ${_data}/model.json --out ${_w}/x.json --effects added_mass,warp)
    # Implausible fits are not findings: a truth beyond the catalogue's bound (k <= 20) is flagged,
    # and data off the model's scale (a model with 4x the resistance: terminal speed halved) is warned.
    diagnosis_cli(diagnosis_cli_synth_bound 0 "^$" ${_synth} --out ${_w}/bound.csv --effect added_mass:k=30
        --samples 1200 --seed 6)
    diagnosis_cli(diagnosis_cli_at_bound 0 "verdict: unexplained.  every fitted candidate has a parameter at its bound or with a degenerate covariance; not used \\(a parameter at its bound or with a degenerate covariance\\): added_mass \\(added_mass.k at_bound\\)"
        ${_diag} --data ${_w}/bound.csv --model ${_w}/model.json --out ${_w}/bound.json --effects added_mass)
    set_tests_properties(diagnosis_cli_at_bound PROPERTIES DEPENDS "diagnosis_cli_synth_bound;diagnosis_cli_synth")
    diagnosis_cli(diagnosis_cli_scale 0 "warning: measured speed up to [0-9.]+ m/s \\(run '[0-9]+'\\) is [0-9.]+ times the nominal model's terminal speed [0-9.]+ m/s at the largest thrust"
        ${_diag} --data ${_w}/lag.csv --model ${_data}/model_4d.json --out ${_w}/scale.json --effects resistance_scale)
    set_tests_properties(diagnosis_cli_scale PROPERTIES DEPENDS diagnosis_cli_synth)
endif()

# The CSV reader's fuzz target (libFuzzer with clang; a replay driver otherwise).
add_subdirectory("${CMAKE_CURRENT_SOURCE_DIR}/../../fuzz" "${CMAKE_CURRENT_BINARY_DIR}/fuzz")
