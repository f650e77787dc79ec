# STPLAN_SANITIZE: build every target of this project with AddressSanitizer and UndefinedBehaviorSanitizer
# (plus float-cast-overflow, which GCC's "undefined" group leaves out), stop at the first report, and run
# the tests with the options and suppressions in tests/sanitizers/SanitizerDefaults.cpp. Third-party libraries (OMPL, Ceres, yaml-cpp) are
# Debian's uninstrumented builds: ASan still sees their heap through the interposed allocator.
option(STPLAN_SANITIZE "Build with -fsanitize=address,undefined,float-cast-overflow" OFF)
add_feature_info(sanitizers STPLAN_SANITIZE "ASan + UBSan build (options in tests/sanitizers/)")

if(STPLAN_SANITIZE)
    set(STPLAN_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
                               -fno-omit-frame-pointer)
    add_compile_options(${STPLAN_SANITIZER_FLAGS})
    add_link_options(${STPLAN_SANITIZER_FLAGS})
    # Eigen 3.4 stops trusting glibc's 16-byte aligned malloc when it sees __SANITIZE_ADDRESS__ and switches to
    # its own offset-storing allocator (handmade_aligned_malloc/free). Matrices that the uninstrumented libceres
    # allocates with plain malloc are then freed by our instrumented code with handmade_aligned_free, which frees
    # the wrong address (ASan: "attempting free on address which was not malloc()-ed"). Telling Eigen that malloc
    # is aligned, as it is on this platform and as libceres was compiled, keeps both sides on malloc/free.
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
    # Tests that repeat one check many times (tests/common/SanitizerScale.h) run fewer repetitions in this build.
    add_compile_definitions(STPLAN_SANITIZE=1)
    # The runtimes' default options and the third-party leak suppressions, linked into every executable.
    add_library(stplan_sanitizer_defaults OBJECT ${PROJECT_SOURCE_DIR}/tests/sanitizers/SanitizerDefaults.cpp)
endif()

# stplan_link_sanitizer_defaults(target): gives an executable the sanitizer suite's default options.
function(stplan_link_sanitizer_defaults target)
    if(STPLAN_SANITIZE)
        target_sources(${target} PRIVATE $<TARGET_OBJECTS:stplan_sanitizer_defaults>)
    endif()
endfunction()

# STPLAN_FUZZ: build the libFuzzer harnesses of tests/fuzz/ (clang only; scripts/fuzz.sh configures it). Every target
# gets the fuzzer's coverage instrumentation and ASan + UBSan, so the readers under test are instrumented too.
option(STPLAN_FUZZ "Build the libFuzzer harnesses in tests/fuzz/ (clang)" OFF)
add_feature_info(fuzz STPLAN_FUZZ "libFuzzer harnesses (scripts/fuzz.sh)")
if(STPLAN_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "STPLAN_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined,float-cast-overflow)
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
