// libFuzzer harness for `stplan merge`'s reading of shard folders: two shards of one batch are written once (a small
// eval of Straight on sim, shards 0/2 and 1/2), then every input replaces files of the second shard and the two are
// merged. Any input either merges or raises stplan::world::InputError; anything else (another exception, a crash, a
// sanitizer report, a hang) is a defect.
//
// An input is up to five parts separated by a form feed (0x0C): the second shard's runs_detail.csv, batch.info,
// trajectories.csv, scenes.csv and plans.csv, in this order; a part not given keeps the shard's real file.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "stplan/benchmarks/BatchFiles.h"
#include "stplan/benchmarks/CommandLine.h"
#include "stplan/world/Exception.h"

namespace
{
namespace fs = std::filesystem;

const char *const SHARD_FILES[] = {"runs_detail.csv", "batch.info", "trajectories.csv", "scenes.csv", "plans.csv"};

/** The two shards, written once per process into a folder of its own (removed at exit), and the second shard's
    real files, restored before every input. */
class ShardPair
{
public:
    ShardPair() : root_(fs::temp_directory_path() / ("stplan_fuzz_merge_" + std::to_string(::getpid())))
    {
        fs::remove_all(root_);
        for (int i = 0; i < 2; ++i)
        {
            const std::string shard = (root_ / ("shard" + std::to_string(i))).string();
            const int code = stplan::benchmarks::runCommandLine(
                {"eval", "--scenario", "sim", "--planner", "Straight", "--trials", "2", "--seed", "1", "--set",
                 "max_time=2", "--set", "obstacles=2", "--shard", std::to_string(i) + "/2", "--out", shard});
            if (code != 0)
                throw std::runtime_error("MergeFuzzer: cannot write the shard " + shard);
        }
        for (const char *file : SHARD_FILES)
        {
            std::ifstream in(second() / file, std::ios::binary);
            original_.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        }
    }
    ~ShardPair()
    {
        std::error_code ignored;
        fs::remove_all(root_, ignored);
    }
    ShardPair(const ShardPair &) = delete;
    ShardPair &operator=(const ShardPair &) = delete;

    fs::path first() const { return root_ / "shard0"; }
    fs::path second() const { return root_ / "shard1"; }
    fs::path merged() const { return root_ / "merged"; }

    /** Writes the input's parts over the second shard's files (the others get their real text back). */
    void write(const std::string &input) const
    {
        std::vector<std::string> parts(1);
        for (const char c : input)
            if (c == '\f' && parts.size() < original_.size())
                parts.emplace_back();
            else
                parts.back() += c;
        for (std::size_t i = 0; i < original_.size(); ++i)
        {
            std::ofstream out(second() / SHARD_FILES[i], std::ios::binary | std::ios::trunc);
            out << (i < parts.size() ? parts[i] : original_[i]);
            if (!out)
                throw std::runtime_error("MergeFuzzer: cannot write into " + second().string());
        }
    }

private:
    fs::path root_;
    std::vector<std::string> original_;
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    static const ShardPair shards;
    shards.write(std::string(reinterpret_cast<const char *>(data), size));
    fs::remove_all(shards.merged());
    try
    {
        const auto rows = stplan::benchmarks::BatchFiles::merge({shards.first().string(), shards.second().string()},
                                                                shards.merged().string());
        (void)rows.size();
    }
    catch (const stplan::world::InputError &)
    {
    }
    return 0;
}
