# CLI tests of --derive / --speed (data/derive.hpp) and --model-out (report/model_out.hpp),
# included by CMakeLists.txt inside its CLI block (diagnosis_cli, _diag, _data, _w defined
# there): every error with exit code 1 and its one-line message.
set(_frames --data ${_data}/frames.csv --model ${_data}/model.json --out ${_w}/x.json)
# frames_error(name message-regex flags...): sectan-diagnose on frames.csv must fail with it.
function(frames_error name expect_regex)
    diagnosis_cli(${name} 1 "^sectan-diagnose: error: ${expect_regex}" ${_diag} ${_frames} ${ARGN})
endfunction()
frames_error(diagnosis_cli_derive_unknown_column
    ".*frames.csv: --derive 'u_b=speed\\*cos\\(headin deg\\)', column 15: unknown column 'headin' \\(columns: t, thrust, speed, heading, v, r\\)\n$"
    --derive "u_b=speed*cos(headin deg)")
frames_error(diagnosis_cli_derive_syntax
    "--derive 'u_b=speed\\*cos\\(heading deg', column 26: missing '\\)'\n$"
    --derive "u_b=speed*cos(heading deg")
frames_error(diagnosis_cli_derive_deg_call
    "--derive 'x=deg\\(heading\\)', column 3: 'deg' is a postfix operator, not a function"
    --derive "x=deg(heading)")
frames_error(diagnosis_cli_derive_clash
    ".*frames.csv: --derive 'v=speed\\*2': 'v' is already a column; name the derived column differently"
    --derive "v=speed*2")
frames_error(diagnosis_cli_derive_not_finite
    ".*frames.csv: --derive 's=sqrt\\(v\\)': run 'Z', sample 8 \\(t = 0.35 s run-local, 100.35 s in the file\\): the result -?nan is not finite \\(v = -0.01\\)\n$"
    --derive "s=sqrt(v)")
frames_error(diagnosis_cli_derive_later_uses_earlier
    ".*frames.csv: --derive 'b=1/a': run 'Z', sample 1 .*: the result inf is not finite \\(a = 0\\)\n$"
    --derive "a=v-0.2" --derive "b=1/a")
frames_error(diagnosis_cli_speed_unknown
    ".*frames.csv: --speed 'u_b' is not a channel of the data \\(channels: v, r; derive one with --derive NAME=EXPR\\)\n$"
    --speed u_b)
# knots and back: the speed the model fits is a derived column, the verdict that of the file's;
# the holdout file gets the same columns (else --speed u would not be found there).
diagnosis_cli(diagnosis_cli_derive_speed 0 "verdict: explained by engine_lag engine_lag.tau=14.9" ${_diag}
    --data ${_w}/lag.csv --model ${_w}/model.json --out ${_w}/lag_derived.json --jobs 2 --quiet
    --holdout ${_w}/lag.csv --derive "kn=speed*3600/1852" --derive "u=kn*1852/3600" --speed u)
set_tests_properties(diagnosis_cli_derive_speed PROPERTIES DEPENDS diagnosis_cli_synth)

# --model-out: the recalibrated model as "sectan.surge_model/1" (loader errors: test_diagnosis_model_out);
# an output like the others: never an input, never another output, checked before any work.
diagnosis_cli(diagnosis_cli_model_out 0 "verdict: explained by engine_lag" ${_diag} --data ${_w}/lag.csv
    --model ${_w}/model.json --out ${_w}/lag_mo.json --model-out ${_w}/lag_recalibrated.json --jobs 2 --quiet)
diagnosis_cli(diagnosis_cli_model_out_file 0
    "\"effects\": \\[[^]]*\"id\": \"engine_lag\",[^]]*\"tau\": {[^}]*\"value\": 14\\.9.*\"schema\": \"sectan.surge_model/1\""
    ${CMAKE_COMMAND} -E cat ${_w}/lag_recalibrated.json)
set_tests_properties(diagnosis_cli_model_out PROPERTIES DEPENDS diagnosis_cli_synth)
set_tests_properties(diagnosis_cli_model_out_file PROPERTIES DEPENDS diagnosis_cli_model_out)
frames_error(diagnosis_cli_model_out_is_data
    "--model-out .*frames.csv: is the --data file \\(.*frames.csv\\); name another output file"
    --model-out ${_data}/frames.csv)
frames_error(diagnosis_cli_model_out_is_out "--model-out .*/x.json: is also the --out file" --model-out ${_w}/x.json)
