# CLI tests of --derive / --speed (data/derive.hpp) and --model-out (report/model_out.hpp), included by CMakeLists.txt inside its CLI
# block (diagnosis_cli, _diag, _data, _w defined there): every error with exit code and message.
set(_frames --data ${_data}/frames.csv --model ${_data}/model.json --out ${_w}/x.json)
diagnosis_cli(diagnosis_cli_derive_unknown_column 1
    "^sectan-diagnose: error: .*frames.csv: --derive 'u_b=speed\\*cos\\(headin deg\\)', column 15: unknown column 'headin' \\(columns: t, thrust, speed, heading, v, r\\)\n$"
    ${_diag} ${_frames} --derive "u_b=speed*cos(headin deg)")
diagnosis_cli(diagnosis_cli_derive_syntax 1
    "^sectan-diagnose: error: --derive 'u_b=speed\\*cos\\(heading deg', column 26: missing '\\)'\n$"
    ${_diag} ${_frames} --derive "u_b=speed*cos(heading deg")
diagnosis_cli(diagnosis_cli_derive_deg_call 1
    "^sectan-diagnose: error: --derive 'x=deg\\(heading\\)', column 3: 'deg' is a postfix operator, not a function"
    ${_diag} ${_frames} --derive "x=deg(heading)")
diagnosis_cli(diagnosis_cli_derive_clash 1
    "^sectan-diagnose: error: .*frames.csv: --derive 'v=speed\\*2': 'v' is already a column; name the derived column differently"
    ${_diag} ${_frames} --derive "v=speed*2")
diagnosis_cli(diagnosis_cli_derive_not_finite 1
    "^sectan-diagnose: error: .*frames.csv: --derive 's=sqrt\\(v\\)': run 'Z', sample 8 \\(t = 0.35 s run-local, 100.35 s in the file\\): the result -?nan is not finite \\(v = -0.01\\)\n$"
    ${_diag} ${_frames} --derive "s=sqrt(v)")
diagnosis_cli(diagnosis_cli_derive_later_uses_earlier 1
    "^sectan-diagnose: error: .*frames.csv: --derive 'b=1/a': run 'Z', sample 1 .*: the result inf is not finite \\(a = 0\\)\n$"
    ${_diag} ${_frames} --derive "a=v-0.2" --derive "b=1/a")
diagnosis_cli(diagnosis_cli_speed_unknown 1
    "^sectan-diagnose: error: .*frames.csv: --speed 'u_b' is not a channel of the data \\(channels: v, r; derive one with --derive NAME=EXPR\\)\n$"
    ${_diag} ${_frames} --speed u_b)
# knots and back: the speed the model fits is a derived column, the verdict that of the file's.
diagnosis_cli(diagnosis_cli_derive_speed 0 "verdict: explained by engine_lag engine_lag.tau=14.9" ${_diag}
    --data ${_w}/lag.csv --model ${_w}/model.json --out ${_w}/lag_derived.json --jobs 2 --quiet
    --derive "kn=speed*3600/1852" --derive "u=kn*1852/3600" --speed u)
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
diagnosis_cli(diagnosis_cli_model_out_is_data 1
    "^sectan-diagnose: error: --model-out .*frames.csv: is the --data file \\(.*frames.csv\\); name another output file"
    ${_diag} ${_frames} --model-out ${_data}/frames.csv)
diagnosis_cli(diagnosis_cli_model_out_is_out 1 "^sectan-diagnose: error: --model-out .*/x.json: is also the --out file"
    ${_diag} ${_frames} --model-out ${_w}/x.json)
