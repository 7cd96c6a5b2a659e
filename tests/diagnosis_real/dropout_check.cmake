# Issue 14: one dropout (-999 m/s) in the real KVLCC2 data must not flip the verdict. Copies the
# data into WORK with line LINE's speed replaced, runs DIAG on it and checks that the output
# matches EXPECT (the clean data's verdict and the excluded sample). "SKIPPED:" without the data.
if(NOT EXISTS "${DATA}/zigzag-dev.csv")
    message("SKIPPED: ${DATA}/zigzag-dev.csv not found")
    return()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -DIN=${DATA}/zigzag-dev.csv -DOUT=${WORK}/kvlcc2_dropout.csv -DLINE=${LINE}
    -DCOLUMN=4 -DVALUE=-999 -P "${EDIT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "editing the copy failed")
endif()
execute_process(COMMAND ${DIAG} --data ${WORK}/kvlcc2_dropout.csv --model ${DATA}/model.json
    --out ${WORK}/kvlcc2_dropout.json --jobs 2 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT "${out}" MATCHES "${EXPECT}")
    message(FATAL_ERROR "exit ${rc}; output does not match '${EXPECT}'\nstdout: ${out}\nstderr: ${err}")
endif()
message("dropout excluded, verdict unchanged")
