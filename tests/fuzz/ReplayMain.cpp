// Replays a fuzz corpus through a harness without libFuzzer, so that the normal (GCC) build runs every corpus
// file, including each crash and slow input ever found, as a regression test:
//     <harness>_replay [--max-seconds S] DIR...
// feeds every regular file below each DIR to LLVMFuzzerTestOneInput and exits 0 when none of them fails and, with
// --max-seconds, none took longer than S seconds of wall time (a bound on what one input may cost, far above what
// any should: a slow input is a defect the fuzzer reports as a timeout).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size);

namespace
{
/** The regular files below the folders, sorted. */
std::vector<std::filesystem::path> corpusFiles(const std::vector<std::string> &folders)
{
    std::vector<std::filesystem::path> files;
    for (const std::string &folder : folders)
        for (const auto &entry : std::filesystem::recursive_directory_iterator(folder))
            if (entry.is_regular_file())
                files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

/** Feeds one file to the harness and returns how long it took, s. */
double replay(const std::filesystem::path &file)
{
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    std::printf("replay: %s (%zu bytes)", file.string().c_str(), bytes.size());
    std::fflush(stdout);
    const auto begin = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t *>(bytes.data()), bytes.size());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    std::printf(" %.3f s\n", seconds);
    return seconds;
}
}  // namespace

int main(int argc, char **argv)
{
    double maxSeconds = 0.0;  // 0: no bound
    std::vector<std::string> folders;
    for (int i = 1; i < argc; ++i)
    {
        if (std::strcmp(argv[i], "--max-seconds") == 0 && i + 1 < argc)
            maxSeconds = std::atof(argv[++i]);
        else
            folders.emplace_back(argv[i]);
    }
    const std::vector<std::filesystem::path> files = corpusFiles(folders);
    if (files.empty())
    {
        std::fprintf(stderr, "replay: no corpus files\n");
        return 1;
    }
    std::size_t slow = 0;
    for (const auto &file : files)
        if (const double seconds = replay(file); maxSeconds > 0.0 && seconds > maxSeconds)
        {
            std::fprintf(stderr, "replay: %s took %.3f s, more than the bound of %g s\n", file.string().c_str(),
                         seconds, maxSeconds);
            ++slow;
        }
    if (slow > 0)
    {
        std::printf("replay: %zu inputs, %zu slower than %g s\n", files.size(), slow, maxSeconds);
        return 1;
    }
    std::printf("replay: %zu inputs, none failed\n", files.size());
    return 0;
}
