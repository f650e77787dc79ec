#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "stplan/benchmarks/CommandLine.h"

namespace stplan::benchmarks::test
{
/** \brief What one in-process run of the stplan tool did: its exit code and what it wrote. */
struct ToolRun
{
    int code;
    std::string out;
    std::string errors;
};

/** \brief Runs the tool in-process with these arguments, capturing its standard output and error. */
inline ToolRun runTool(const std::vector<std::string> &arguments)
{
    testing::internal::CaptureStderr();
    testing::internal::CaptureStdout();
    const int code = runCommandLine(arguments);
    std::string errors = testing::internal::GetCapturedStderr();
    std::string out = testing::internal::GetCapturedStdout();
    return {code, std::move(out), std::move(errors)};
}

/** \brief The file's whole text (empty if it cannot be read). */
inline std::string readFile(const std::filesystem::path &path)
{
    std::ifstream in(path);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}
}  // namespace stplan::benchmarks::test
