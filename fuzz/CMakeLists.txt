# Fuzzing the trial-data CSV reader.
#
# With clang (-fsanitize=fuzzer supported): `fuzz_csv` is a libFuzzer binary with ASan/UBSan;
# a 20 000-run smoke test is registered. With other compilers: `fuzz_csv_replay` runs the same
# entry point on the seed corpus plus deterministic random mutations (not coverage-guided).
# See docs/diagnosis.md for the >= 10 minute libFuzzer run.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] SECTAN_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)

file(GLOB _corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/*")
if(SECTAN_HAVE_LIBFUZZER)
    add_executable(fuzz_csv fuzz_csv.cpp)
    target_link_libraries(fuzz_csv PRIVATE sectan::diagnosis)
    target_compile_options(fuzz_csv PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -g -O1)
    target_link_options(fuzz_csv PRIVATE -fsanitize=fuzzer,address,undefined)
    if(BUILD_TESTING OR SECTAN_TESTS_ENABLED)
        file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/work-corpus")
        add_test(NAME diagnosis_fuzz_csv_smoke COMMAND fuzz_csv -runs=20000 -seed=1 -max_len=4096
            "${CMAKE_CURRENT_BINARY_DIR}/work-corpus" "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
        set_tests_properties(diagnosis_fuzz_csv_smoke PROPERTIES LABELS diagnosis TIMEOUT 300)
    endif()
else()
    add_executable(fuzz_csv_replay fuzz_csv.cpp replay_main.cpp)
    target_link_libraries(fuzz_csv_replay PRIVATE sectan::diagnosis)
    add_test(NAME diagnosis_fuzz_csv_replay COMMAND fuzz_csv_replay --mutations 20000 ${_corpus})
    set_tests_properties(diagnosis_fuzz_csv_replay PROPERTIES LABELS diagnosis TIMEOUT 300
        PASS_REGULAR_EXPRESSION "without a crash")
endif()
