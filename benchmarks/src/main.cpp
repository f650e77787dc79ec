#include <string>
#include <vector>

#include "stplan/benchmarks/CommandLine.h"

int main(int argc, char **argv)
{
    return stplan::benchmarks::runCommandLine(std::vector<std::string>(argv + 1, argv + argc));
}
