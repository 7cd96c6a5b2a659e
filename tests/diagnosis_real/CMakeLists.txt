# Issue 7: channel force terms, holdout validation, ambiguity, the HTML report (label `diagnosis`,
# generated data), the KVLCC2 zigzag campaign on real measurements (label `real-data`) and the
# report rendered in headless Chromium (label `browser`). The real data is read from
# ../shared/data/kvlcc2-hsva beside the source tree and never copied into it; without it the
# real-data tests are reported as skipped, with a message.
set(_root "${CMAKE_CURRENT_SOURCE_DIR}/../..") # the sectan source tree (= PROJECT_SOURCE_DIR)
set(_kvlcc2 "${_root}/../shared/data/kvlcc2-hsva")
if(SECTAN_DATA_DIR)
    set(_kvlcc2 "${SECTAN_DATA_DIR}/kvlcc2-hsva")
endif()
cmake_path(NORMAL_PATH _kvlcc2)
set(_out "${CMAKE_CURRENT_BINARY_DIR}/artifacts")
file(MAKE_DIRECTORY "${_out}")
set(_browser "${CMAKE_CURRENT_SOURCE_DIR}/browser_check.cmake")

sectan_add_test(test_diagnosis_channels SOURCES test_channels.cpp LIBRARIES sectan::diagnosis
    LABELS diagnosis TIMEOUT 600)
set_tests_properties(test_diagnosis_channels PROPERTIES
    ENVIRONMENT "SECTAN_HTML_OUT=${_out}/synthetic_report.html;SECTAN_CSV_OUT=${_out}"
    FIXTURES_SETUP diagnosis_synthetic_html)

# The CLI flags of issue 7 (--channels, --holdout, --html, force:... ids).
if(TARGET sectan-diagnose)
    set(_cli "${_root}/tests/diagnosis/cli_check.cmake")
    set(_diag $<TARGET_FILE:sectan-diagnose>)
    function(channel_cli name expect_rc expect_regex)
        string(REPLACE ";" "|" _cmd "${ARGN}")
        add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=${expect_rc} "-DEXPECT=${expect_regex}"
            -DWORK=${_out} "-DCMD=${_cmd}" -P "${_cli}")
        set_tests_properties(${name} PROPERTIES LABELS diagnosis FIXTURES_REQUIRED diagnosis_synthetic_html)
    endfunction()
    channel_cli(diagnosis_cli_holdout_html 0 "verdict: explained by force:[xy]\\^2.*held-out metrics from 2 run"
        ${_diag} --data ${_out}/channel_train.csv --model ${_out}/channel_model.json --out ${_out}/cli.json
        --holdout ${_out}/channel_holdout.csv --html ${_out}/cli_report.html --channels x,y --jobs 2)
    channel_cli(diagnosis_cli_bad_channel 1 "channel_train.csv: --channels names 'q', which is not a column" ${_diag}
        --data ${_out}/channel_train.csv --model ${_out}/channel_model.json --out ${_out}/x.json --channels x,q)
    # --channels y,y is y once: no force:y*y, each term of y ranked once.
    add_test(NAME diagnosis_cli_duplicate_channels COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=0 "-DEXPECT=  force:y\\^2 +[0-9]"
        "-DREJECT=force:y\\*y|speed\\^2|  force:y\\^2 +[0-9].*  force:y\\^2 +[0-9]" -DWORK=${_out}
        "-DCMD=${_diag}|--data|${_out}/channel_train.csv|--model|${_out}/channel_model.json|--out|${_out}/dup.json|--channels|y,y|--quiet|--jobs|2"
        -P "${_cli}")
    set_tests_properties(diagnosis_cli_duplicate_channels PROPERTIES LABELS diagnosis
        FIXTURES_REQUIRED diagnosis_synthetic_html)
    # --speed-scaled adds the x^2*speed^2 terms the KVLCC2 example uses (the test above: none without it).
    add_test(NAME diagnosis_cli_speed_scaled COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=0 "-DEXPECT=  force:y\\^2\\*speed\\^2 +[0-9]"
        -DWORK=${_out}
        "-DCMD=${_diag}|--data|${_out}/channel_train.csv|--model|${_out}/channel_model.json|--out|${_out}/scaled.json|--channels|y|--speed-scaled|--quiet|--jobs|2"
        -P "${_cli}")
    set_tests_properties(diagnosis_cli_speed_scaled PROPERTIES LABELS diagnosis FIXTURES_REQUIRED diagnosis_synthetic_html)
    channel_cli(diagnosis_cli_bad_term 1 "effect id 'force:x\\^0', column 9: exponent 0 outside 1..8" ${_diag}
        --data ${_out}/channel_train.csv --model ${_out}/channel_model.json --out ${_out}/x.json
        --effects force:x^0)
    # Issue 14: one -999 m/s dropout in a copy of the KVLCC2 data is excluded; the verdict stays
    # the clean data's (docs/kvlcc2.md section 5: force:v*delta, k = -372.8 N s/m; the structure
    # search's three-term model fails the gap guard against it).
    add_test(NAME diagnosis_real_kvlcc2_dropout COMMAND ${CMAKE_COMMAND} -DDATA=${_kvlcc2} -DWORK=${_out} -DLINE=2001
        -DDIAG=${_diag} "-DEXPECT=verdict: explained by force:v\\*delta force:v\\*delta.k=-372\\..*excluded +run Z_10_05 +t +99.950 speed +-999 "
        -DEDIT=${_root}/tests/diagnosis/edit_csv.cmake -P "${CMAKE_CURRENT_SOURCE_DIR}/dropout_check.cmake")
    set_tests_properties(diagnosis_real_kvlcc2_dropout PROPERTIES LABELS "real-data" TIMEOUT 900
        SKIP_REGULAR_EXPRESSION "SKIPPED:")
    # Issue 16: the maneuvering family with the published X_vv, X_rr fixed by --priors (docs/kvlcc2.md 4b).
    if(EXISTS "${_kvlcc2}/zigzag-dev.csv")
        add_test(NAME diagnosis_real_kvlcc2_maneuvering_priors COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=0
            "-DEXPECT=verdict: explained by maneuvering maneuvering.X_dd=-2[34]\\.[0-9]+ maneuvering.X_rr=1655 maneuvering.X_vr=71[0-9][0-9] maneuvering.X_vv=-98.7 \\(held-out shrink 0.9[56]\\).*maneuvering in maneuvering \\(U_ref 0.9338 m/s\\)"
            -DWORK=${_out}
            "-DCMD=${_diag}|--data|${_kvlcc2}/zigzag-dev.csv|--model|${CMAKE_CURRENT_SOURCE_DIR}/kvlcc2_model_mmg.json|--out|${_out}/kv_mmg.json|--jobs|2|--quiet|--derive|u_b=speed*cos(heading deg)+v*sin(heading deg)|--derive|v_b=-speed*sin(heading deg)+v*cos(heading deg)|--speed|u_b|--effects|maneuvering|--maneuvering-columns|v_b,r,delta|--priors|${CMAKE_CURRENT_SOURCE_DIR}/kvlcc2_priors_mmg.json"
            -P "${_cli}")
        set_tests_properties(diagnosis_real_kvlcc2_maneuvering_priors PROPERTIES LABELS "real-data" TIMEOUT 900)
    endif()
    add_test(NAME diagnosis_browser_cli COMMAND ${CMAKE_COMMAND}
        -DHTML=${_out}/cli_report.html -DPNG=${_out}/cli_report.png -DFIGURES=5 -DWORK=${_out} -P "${_browser}")
    set_tests_properties(diagnosis_browser_cli PROPERTIES LABELS "diagnosis;browser" TIMEOUT 180
        DEPENDS diagnosis_cli_holdout_html SKIP_REGULAR_EXPRESSION "SKIPPED:")
endif()

# The synthetic report in a real browser: runs wherever Chromium is installed.
add_test(NAME diagnosis_browser_synthetic COMMAND ${CMAKE_COMMAND}
    -DHTML=${_out}/synthetic_report.html -DPNG=${_out}/synthetic_report.png -DFIGURES=5
    -DWORK=${_out} -P "${_browser}")
set_tests_properties(diagnosis_browser_synthetic PROPERTIES LABELS "diagnosis;browser" TIMEOUT 180
    FIXTURES_REQUIRED diagnosis_synthetic_html SKIP_REGULAR_EXPRESSION "SKIPPED:")

# The KVLCC2 campaign: the example with its sanity checks (exit 77 = data absent = skipped).
if(TARGET sectan_example_diagnose_kvlcc2)
    set(_exe $<TARGET_FILE:sectan_example_diagnose_kvlcc2>)
else()
    add_executable(diagnosis_real_kvlcc2 "${_root}/examples/diagnose_kvlcc2.cpp")
    target_link_libraries(diagnosis_real_kvlcc2 PRIVATE sectan::diagnosis)
    set(_exe $<TARGET_FILE:diagnosis_real_kvlcc2>)
endif()
add_test(NAME diagnosis_real_kvlcc2 COMMAND ${_exe} "${_kvlcc2}" --check --jobs 2
    --json "${_out}/kvlcc2_report.json" --html "${_out}/kvlcc2_report.html")
set_tests_properties(diagnosis_real_kvlcc2 PROPERTIES LABELS "real-data" TIMEOUT 900
    SKIP_RETURN_CODE 77 FIXTURES_SETUP diagnosis_kvlcc2_html)

# Its --json/--html go through check_outputs: refused before any work when one is an input. On a
# stand-in folder (the real data is never at stake), which must come out unchanged.
set(_fake "${_out}/fake_kvlcc2")
file(WRITE "${_fake}/zigzag-dev.csv" "run,t,thrust,speed\n")
file(WRITE "${_fake}/model.json" "{}\n")
add_test(NAME diagnosis_kvlcc2_json_is_data COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=1
    "-DEXPECT=diagnose_kvlcc2: error: --json \\./zigzag-dev.csv: is the data file" -DKEEP=${_fake}/zigzag-dev.csv
    -DWORK=${_fake} "-DCMD=${_exe}|${_fake}|--json|./zigzag-dev.csv" -P "${_root}/tests/diagnosis/cli_check.cmake")
set_tests_properties(diagnosis_kvlcc2_json_is_data PROPERTIES LABELS diagnosis)

# Three runs, the resistance view, the structure path and the discrepancy (against speed, and
# against time for each run: the chosen model leaves residual spans).
add_test(NAME diagnosis_browser_kvlcc2 COMMAND ${CMAKE_COMMAND}
    -DHTML=${_out}/kvlcc2_report.html -DPNG=${_out}/kvlcc2_report.png -DFIGURES=9
    -DWORK=${_out} -P "${_browser}")
set_tests_properties(diagnosis_browser_kvlcc2 PROPERTIES LABELS "real-data;browser" TIMEOUT 180
    FIXTURES_REQUIRED diagnosis_kvlcc2_html SKIP_REGULAR_EXPRESSION "SKIPPED:")
