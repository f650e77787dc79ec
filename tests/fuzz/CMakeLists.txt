# Fuzz harnesses for the readers of untrusted input, one LLVMFuzzerTestOneInput per file, with a seed corpus each
# in corpus/<name>/ (every crash input ever found is added there as crash-<what>, every slow one as slow-<what>).
#   - STPLAN_FUZZ=ON (clang, scripts/fuzz.sh): real libFuzzer binaries, <Name>Fuzzer, under ASan and UBSan.
#   - otherwise (the normal build): <Name>FuzzReplay runs the corpus once through the same harness, as a ctest test;
#     in a Release build without the sanitizers it also fails when one input takes more than
#     STPLAN_FUZZ_REPLAY_MAX_SECONDS (a bound on what one input may cost: the slowest corpus file takes about a tenth
#     of it).
set(STPLAN_FUZZ_REPLAY_MAX_SECONDS 3)
set(replay_bound "")
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT STPLAN_SANITIZE)
    set(replay_bound --max-seconds ${STPLAN_FUZZ_REPLAY_MAX_SECONDS})
endif()
set(STPLAN_FUZZ_HARNESSES
    "EthUcyReader|eth_ucy|stplan::scenarios"
    "YamlScenarioReader|yaml|stplan::scenarios"
    "Merge|merge|stplan::benchmarks")

foreach(entry IN LISTS STPLAN_FUZZ_HARNESSES)
    string(REPLACE "|" ";" fields "${entry}")
    list(GET fields 0 harness)
    list(GET fields 1 corpus)
    list(GET fields 2 library)
    if(STPLAN_FUZZ)
        add_executable(${harness}Fuzzer ${harness}Fuzzer.cpp)
        target_link_options(${harness}Fuzzer PRIVATE -fsanitize=fuzzer)
        set(target ${harness}Fuzzer)
    else()
        add_executable(${harness}FuzzReplay ${harness}Fuzzer.cpp ReplayMain.cpp)
        add_test(NAME FuzzReplay.${harness} COMMAND ${harness}FuzzReplay ${replay_bound} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
        set_tests_properties(FuzzReplay.${harness} PROPERTIES TIMEOUT 300)
        stplan_link_sanitizer_defaults(${harness}FuzzReplay)
        set(target ${harness}FuzzReplay)
    endif()
    target_link_libraries(${target} PRIVATE ${library} stplan_warnings)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
