// Default options of the sanitizer suite (cmake -DSTPLAN_SANITIZE=ON), compiled into every executable of that
// build: the tests, the stplan tool and the benchmark targets. The runtimes read these hooks at start-up, so a
// test run by ctest, a script that calls stplan, or a program started by hand all run under the same rules.
// ASAN_OPTIONS, LSAN_OPTIONS and UBSAN_OPTIONS in the environment still add to or override them.

extern "C"
{
    // Stop at the first error of any kind; look for leaks at exit; catch stack use after return.
    const char *__asan_default_options()
    {
        return "detect_leaks=1:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:"
               "check_initialization_order=1:strict_init_order=1";
    }

    const char *__ubsan_default_options()
    {
        return "print_stacktrace=1:halt_on_error=1";
    }

    // Leaks in third-party libraries, each one checked to be a defect there and not in stplan.
    // - OMPL 1.5.2's LazyPRM::solve() allocates a work state, and frees it only on its normal return: when
    //   constructSolution() throws "Could not find solution path" (start and goal in one roadmap component that
    //   only infinite-cost, backward-in-time edges join; ValidatedPlanner catches it as a failed query), the state
    //   leaks, 16 bytes and its components per throw (48 throws in AllPlannersTest's LazyPRM case). The roadmap's
    //   own states, which its defaulted destructor also leaked, are freed by stplan's RoadmapFreeingLazyPRM
    //   (planners/src/wrappers/OmplPlanners.cpp), so they are not suppressed.
    // - OMPL 1.5.2's FMT::solve(), with extended FMT* (its default), allocates a motion before the loop that samples
    //   and connects new states while the open set is empty, `while (!ptc && Open_.empty())`, and adds it to the
    //   tree only when a connection succeeds: when the termination condition fires first, the motion and its state
    //   leak (112 bytes and the state, a few times in a hundred runs of AllPlannersTest's FMT case, depending on
    //   when the time budget runs out). The motion is a local of solve(), out of reach of any wrapper.
    const char *__lsan_default_suppressions()
    {
        return "leak:ompl::geometric::LazyPRM::solve\n"
               "leak:ompl::geometric::FMT::solve\n";
    }
}
