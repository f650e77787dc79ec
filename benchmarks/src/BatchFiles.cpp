#include "stplan/benchmarks/BatchFiles.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "TextValues.h"
#include "stplan/benchmarks/EvalOptionTable.h"
#include "stplan/world/Exception.h"

namespace stplan::benchmarks
{
namespace
{
/** The path without the slashes that end it ("out/" is the folder out, whose staging folder is beside it). */
std::string withoutTrailingSlashes(std::string path)
{
    while (path.size() > 1 && path.back() == '/')
        path.pop_back();
    return path;
}

/** An output folder written whole or not at all: the files go into a staging folder beside it (DIR.partial-PID),
    each written and checked, and commit() moves them in once all are; a folder not committed is removed. */
class StagedFolder
{
public:
    /** Checks that `target` can become the output folder (creating its parent folders) and creates the staging
        folder; throws stplan::world::InputError naming --out otherwise. */
    explicit StagedFolder(std::string target)
        : target_(std::move(target)),
          staging_(withoutTrailingSlashes(target_) + ".partial-" + std::to_string(::getpid()))
    {
        namespace fs = std::filesystem;
        std::error_code error;
        if (fs::exists(fs::symlink_status(target_, error)) && !fs::is_directory(target_, error))
            throw world::InputError("--out " + target_ + ": exists and is not a folder");
        const fs::path parent = fs::path(withoutTrailingSlashes(target_)).parent_path();
        if (!parent.empty() && (fs::create_directories(parent, error), error))
            throw world::InputError("--out " + target_ + ": cannot create the folder " + parent.string());
        fs::remove_all(staging_, error);
        if (!fs::create_directory(staging_, error) || error)
            throw world::InputError("--out " + target_ + ": cannot create the folder " + staging_.string());
        if (fs::exists(target_, error) && ::access(target_.c_str(), W_OK | X_OK) != 0)
            throw world::InputError("--out " + target_ + ": cannot write into the folder");
    }

    ~StagedFolder()
    {
        std::error_code error;
        if (!committed_)
            std::filesystem::remove_all(staging_, error);
    }

    StagedFolder(const StagedFolder &) = delete;
    StagedFolder &operator=(const StagedFolder &) = delete;

    void write(const std::string &file, const std::string &text)
    {
        detail::writeTextFile((staging_ / file).string(), text, "--out " + target_);
        files_.push_back(file);
    }

    /** Moves the files into the output folder: the staging folder becomes it if it does not exist, else each file
        replaces its namesake (after checking that none is a folder). */
    void commit()
    {
        namespace fs = std::filesystem;
        std::error_code error;
        if (!fs::exists(target_, error))
        {
            fs::rename(staging_, target_, error);
            if (error)
                throw world::InputError("--out " + target_ + ": cannot rename " + staging_.string() + " to it");
            committed_ = true;
            return;
        }
        for (const auto &file : files_)
            if (fs::is_directory(fs::symlink_status(fs::path(target_) / file, error)))
                throw world::InputError("--out " + target_ + ": cannot replace " + file + ", a folder");
        for (const auto &file : files_)
        {
            fs::rename(staging_ / file, fs::path(target_) / file, error);
            if (error)
                throw world::InputError("--out " + target_ + ": cannot move " + file + " into it");
        }
        fs::remove(staging_, error);
        committed_ = true;
    }

private:
    std::string target_;
    std::filesystem::path staging_;
    std::vector<std::string> files_;
    bool committed_{false};
};

std::ifstream openForReading(const std::string &directory, const std::string &file)
{
    const std::string path = (std::filesystem::path(directory) / file).string();
    std::ifstream stream(path);
    if (!stream)
        throw world::InputError(path + ": cannot open (is " + directory + " a shard's output folder?)");
    return stream;
}

std::string format(double value)
{
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.4f", value);
    return buffer;
}

/** A line of trajectories.csv or scenes.csv with the key it sorts by in a merge. */
struct KeyedLine
{
    std::size_t rank;
    std::size_t order;
    std::string text;
};

/** The header, then the lines in the order of their keys. */
std::string sortedText(const char *header, std::vector<KeyedLine> lines)
{
    std::stable_sort(lines.begin(), lines.end(),
                     [](const KeyedLine &a, const KeyedLine &b)
                     { return std::tie(a.rank, a.order) < std::tie(b.rank, b.order); });
    std::string text = std::string(header) + '\n';
    for (const auto &line : lines)
        text += line.text + '\n';
    return text;
}

const char *TRAJECTORY_HEADER = "sweep_value,planner,scenario,trial,t,x,y";
const char *SCENE_HEADER = "sweep_value,scenario,trial,id,t,x,y";
const char *PLAN_HEADER = "sweep_value,planner,scenario,trial,plan_t,used,t,x,y";

/** The first `count` fields of a line of trajectories.csv (4: sweep value, planner, scenario, trial) or of
    scenes.csv (3: sweep value, scenario, trial), joined: the key that finds the trial a line belongs to. */
std::string joinFields(const std::vector<std::string> &fields, std::size_t count)
{
    std::string key = fields[0];
    for (std::size_t i = 1; i < count; ++i)
        key += "," + fields[i];
    return key;
}

void writeOutputs(StagedFolder &folder, const std::string &parameter, const std::string &information,
                  const std::vector<TrialResult> &results,
                  const std::vector<std::pair<std::size_t, std::size_t>> &positions,
                  const std::vector<SummaryRow> &rows)
{
    std::ostringstream runs;
    EvalReport::writeRuns(runs, results, parameter);
    folder.write("runs.csv", runs.str());
    std::ostringstream summary;
    EvalReport::writeSummary(summary, rows, parameter);
    folder.write("summary.csv", summary.str());
    std::ostringstream full;
    EvalReport::writeSummaryFull(full, rows, parameter);
    folder.write("summary_full.csv", full.str());
    std::ostringstream detail;
    EvalReport::writeRunsDetail(detail, results, positions);
    folder.write("runs_detail.csv", detail.str());
    folder.write("batch.info", "parameter=" + parameter + '\n' + information);
}

/** The lines of batch.info after the settings that say which batch it is: the seed, the trial count, the planners
    and each setting's value and scenario (with what the scenario's --set keys made of it, its description). */
std::string batchIdentity(const TrialBatch &batch)
{
    std::string lines = "batch.seed=" + std::to_string(batch.seed()) +
                        "\nbatch.trials=" + std::to_string(batch.trials()) + "\nbatch.planners=";
    for (std::size_t p = 0; p < batch.planners().size(); ++p)
        lines += (p == 0 ? "" : ",") + batch.planners()[p];
    lines += '\n';
    for (std::size_t s = 0; s < batch.settings().size(); ++s)
    {
        const EvalSetting &setting = batch.settings()[s];
        const std::string prefix = "batch.setting." + std::to_string(s);
        lines += prefix + ".value=" + setting.value + '\n' + prefix + ".scenario=" + setting.scenario.name + '\n' +
                 prefix + ".description=" + setting.scenario.description + '\n';
    }
    return lines;
}

/** batch.info: the swept parameter's name, the closed-loop settings that label a batch's results, and the batch's
    identity (what merge checks the trials of every shard against). */
struct BatchInformation
{
    std::string parameter;
    /** Every line after the first, as read. */
    std::string settings;
    int trials{0};
    std::vector<std::string> planners;
    /** Each setting's value and scenario name. */
    std::vector<std::pair<std::string, std::string>> values;
};

/** The identity lines of batch.info (after the "batch." prefix) into information; others are settings. */
void readIdentityLine(const std::string &line, const std::string &where, BatchInformation &information)
{
    const std::string key = line.substr(0, line.find('='));
    const std::string value = line.substr(std::min(line.size(), key.size() + 1));
    if (key == "batch.trials")
        information.trials =
            static_cast<int>(detail::parseInteger(value, where + "batch.trials", 1, std::numeric_limits<int>::max()));
    else if (key == "batch.planners")
        information.planners = detail::splitFields(value, ',');
    else if (key.rfind("batch.setting.", 0) == 0 && key.size() > 6 &&
             (key.compare(key.size() - 6, 6, ".value") == 0 || key.compare(key.size() - 9, 9, ".scenario") == 0))
    {
        const bool isValue = key.compare(key.size() - 6, 6, ".value") == 0;
        const std::string index = key.substr(14, key.size() - 14 - (isValue ? 6 : 9));
        const auto s = static_cast<std::size_t>(
            detail::parseInteger(index, where + "setting", 0, static_cast<long long>(information.values.size())));
        if (s == information.values.size())
            information.values.emplace_back();
        (isValue ? information.values[s].first : information.values[s].second) = value;
    }
}

BatchInformation readInformation(const std::string &shard)
{
    const std::string name = shard + "/batch.info";
    auto info = openForReading(shard, "batch.info");
    std::string line;
    std::getline(info, line);
    if (line.rfind("parameter=", 0) != 0)
        throw world::InputError(name + ":1: expected parameter=NAME");
    BatchInformation information;
    information.parameter = line.substr(10);
    for (int lineNumber = 2; std::getline(info, line); ++lineNumber)
    {
        if (line.rfind("batch.", 0) == 0)
            readIdentityLine(line, name + ":" + std::to_string(lineNumber) + ": ", information);
        information.settings += line + '\n';
    }
    if (information.trials < 1 || information.planners.empty() || information.values.empty())
        throw world::InputError(name +
                                ": does not say which batch it is (batch.trials, batch.planners, "
                                "batch.setting.N lines; written by an older stplan?)");
    return information;
}

/** Throws unless the shard's batch.info is the first shard's line by line: shards of one batch only. */
void requireSameBatch(const std::string &first, const std::string &firstText, const std::string &shard,
                      const std::string &text)
{
    const auto firstLines = detail::splitFields(firstText, '\n');
    const auto lines = detail::splitFields(text, '\n');
    for (std::size_t i = 0; i < std::max(firstLines.size(), lines.size()); ++i)
    {
        const std::string a = i < firstLines.size() ? firstLines[i] : "(no line)";
        const std::string b = i < lines.size() ? lines[i] : "(no line)";
        if (a != b)
            throw world::InputError("merge: " + shard + "/batch.info:" + std::to_string(i + 2) + ": " + b + " where " +
                                    first + "/batch.info has " + a + " (not shards of one batch)");
    }
}

/** A trial read back from a shard, with its position in the batch. */
struct PlacedTrial
{
    std::size_t setting;
    std::size_t planner;
    TrialResult result;
};

/** Throws unless the trial read from line `index` (0-based, after the header) of the shard's runs_detail.csv is
    one of the batch's: its position, planner, scenario, value and trial number agree with batch.info. */
void requireTrialOfBatch(const PlacedTrial &trial, const BatchInformation &information, const std::string &name,
                         std::size_t index)
{
    const std::string where = name + ":" + std::to_string(index + 2) + ": ";
    if (trial.setting >= information.values.size() || trial.planner >= information.planners.size())
        throw world::InputError(where + "setting or planner index outside the batch");
    const auto &[value, scenario] = information.values[trial.setting];
    const TrialResult &r = trial.result;
    if (r.planner != information.planners[trial.planner] || r.scenario != scenario || r.sweepValue != value)
        throw world::InputError(where + "planner, scenario or sweep value is not the batch's at that position");
    if (r.trial < 0 || r.trial >= information.trials)
        throw world::InputError(where + "trial " + std::to_string(r.trial) + " outside the batch's " +
                                std::to_string(information.trials) + " trials");
}

/** Every shard's trials in canonical order (by setting, planner, trial); throws if a trial is in two shards. */
std::vector<PlacedTrial> readTrials(const std::vector<std::string> &shards, const BatchInformation &information)
{
    std::vector<PlacedTrial> all;
    for (const auto &shard : shards)
    {
        const std::string name = shard + "/runs_detail.csv";
        auto in = openForReading(shard, "runs_detail.csv");
        std::vector<std::pair<std::size_t, std::size_t>> positions;
        auto trials = EvalReport::readRunsDetail(in, name, &positions);
        for (std::size_t i = 0; i < trials.size(); ++i)
        {
            all.push_back({positions[i].first, positions[i].second, std::move(trials[i])});
            requireTrialOfBatch(all.back(), information, name, i);
        }
    }
    const auto key = [](const PlacedTrial &t) { return std::tie(t.setting, t.planner, t.result.trial); };
    std::sort(all.begin(), all.end(), [&key](const PlacedTrial &a, const PlacedTrial &b) { return key(a) < key(b); });
    for (std::size_t i = 1; i < all.size(); ++i)
        if (key(all[i]) == key(all[i - 1]))
            throw world::InputError("merge: trial " + std::to_string(all[i].result.trial) + " of " +
                                    all[i].result.planner + " appears in two shards");
    return all;
}

/** Where the lines of trajectories.csv, plans.csv and scenes.csv go in a merge: the canonical rank of the trial
    they belong to, found by the key their first fields spell. */
struct LineRanks
{
    std::map<std::string, std::size_t> trajectory;
    std::map<std::string, std::size_t> scene;
};

/** One of the per-trial line files: its name, header, fields per line, and how many leading fields key its trial
    (in which of LineRanks's maps). */
struct LineFile
{
    const char *name;
    const char *header;
    std::size_t fields;
    std::size_t keyFields;
    bool scene;
};
const LineFile TRAJECTORIES{"trajectories.csv", TRAJECTORY_HEADER, 7, 4, false};
const LineFile PLANS{"plans.csv", PLAN_HEADER, 9, 4, false};
const LineFile SCENES{"scenes.csv", SCENE_HEADER, 7, 3, true};

/** The lines of one shard's file, each with the rank of its trial. */
void readKeyedLines(const std::string &shard, const LineFile &file, const LineRanks &ranks, std::size_t &order,
                    std::vector<KeyedLine> &lines)
{
    auto in = openForReading(shard, file.name);
    std::string line;
    if (!std::getline(in, line) || line != file.header)
        throw world::InputError(shard + "/" + file.name + ":1: unexpected header");
    for (int lineNumber = 2; std::getline(in, line); ++lineNumber)
    {
        if (line.empty())
            continue;
        const auto fields = detail::splitFields(line, ',');
        if (fields.size() != file.fields)
            throw world::InputError(shard + "/" + file.name + ":" + std::to_string(lineNumber) + ": expected " +
                                    std::to_string(file.fields) + " fields, found " + std::to_string(fields.size()));
        const auto &rank = file.scene ? ranks.scene : ranks.trajectory;
        const auto it = rank.find(joinFields(fields, file.keyFields));
        lines.push_back({it == rank.end() ? 0 : it->second, order++, line});
    }
}

/** Trajectories, plans and scenes of all shards, re-ordered as the single run writes them. */
void writeMergedLines(StagedFolder &folder, const std::vector<std::string> &shards, const LineRanks &ranks)
{
    for (const LineFile *file : {&TRAJECTORIES, &PLANS, &SCENES})
    {
        std::vector<KeyedLine> lines;
        std::size_t order = 0;
        for (const auto &shard : shards)
            readKeyedLines(shard, *file, ranks, order, lines);
        folder.write(file->name, sortedText(file->header, std::move(lines)));
    }
}

/** trajectories.csv: the executed path of every trial. */
std::string trajectoriesText(const std::vector<TrialResult> &results)
{
    std::ostringstream trajectories;
    trajectories << TRAJECTORY_HEADER << '\n';
    for (const auto &r : results)
        for (const auto &w : r.executed)
            trajectories << r.sweepValue << ',' << r.planner << ',' << r.scenario << ',' << r.trial << ','
                         << format(w.z()) << ',' << format(w.x()) << ',' << format(w.y()) << '\n';
    return trajectories.str();
}

/** plans.csv: every planning call's plan in the trials that record them (EvalOptions::recordedTrials), one line
    per waypoint: when the call was made, whether the robot executed the plan, and the waypoint. */
std::string plansText(const std::vector<TrialResult> &results)
{
    std::ostringstream plans;
    plans << PLAN_HEADER << '\n';
    for (const auto &r : results)
        for (const auto &plan : r.plans)
            for (const auto &w : plan.waypoints)
                plans << r.sweepValue << ',' << r.planner << ',' << r.scenario << ',' << r.trial << ','
                      << format(plan.time) << ',' << (plan.used ? 1 : 0) << ',' << format(w.z()) << ',' << format(w.x())
                      << ',' << format(w.y()) << '\n';
    return plans.str();
}

/** The last step k of scenes.csv's 0.2 s grid with 0.2 k <= maxTime (+1e-9). */
long long sceneSteps(double maxTime)
{
    auto steps = static_cast<long long>(std::floor(maxTime / 0.2));
    while (static_cast<double>(steps + 1) * 0.2 <= maxTime + 1e-9)
        ++steps;
    while (steps >= 0 && static_cast<double>(steps) * 0.2 > maxTime + 1e-9)
        --steps;
    return steps;
}

/** The steps k in [0, steps] whose times t0 + 0.2 k may fall in the track's life (one step of slack at each end;
    positionAt decides), so that the rows of a short-lived track cost nothing at the other steps. */
std::pair<long long, long long> lifeSteps(const world::ObstacleTrack &track, double t0, long long steps)
{
    if (track.times().empty())
        return {0, -1};
    const double first = std::floor((track.beginTime() - t0) / 0.2) - 1.0;
    const double last = track.hasTail() ? static_cast<double>(steps) : std::ceil((track.endTime() - t0) / 0.2) + 1.0;
    return {static_cast<long long>(std::max(0.0, first)),
            static_cast<long long>(std::min(static_cast<double>(steps), last))};
}

/** scenes.csv: the true obstacles of the recorded trials (EvalOptions::recordedTrials) of every setting, every 0.2 s,
   written by the job of the setting's first planner (so by exactly one shard). */
std::string scenesText(const TrialBatch &batch, const std::vector<TrialJob> &jobs,
                       const std::vector<TrialResult> &results)
{
    std::ostringstream scenes;
    scenes << SCENE_HEADER << '\n';
    for (std::size_t i = 0; i < jobs.size(); ++i)
    {
        const EvalSetting &setting = batch.settings()[jobs[i].setting];
        if (static_cast<double>(jobs[i].trial) >= setting.options.recordedTrials || jobs[i].planner != 0)
            continue;
        const world::World world = setting.scenario.worldForTrial(results[i].seed);
        const auto &boundary = world.boundary();
        const Eigen::Vector2d margin = Eigen::Vector2d::Constant(1.0);
        const double t0 = results[i].startTime;
        const long long steps = sceneSteps(setting.options.maxTime);
        for (const auto &track : world.groundTruth().tracks())
            for (auto [k, last] = lifeSteps(track, t0, steps); k <= last; ++k)
            {
                Eigen::Vector2d p;
                const double t = t0 + 0.2 * static_cast<double>(k);
                if (!track.positionAt(t, &p))
                    continue;
                if ((p.array() < (boundary.lowerCorner() - margin).array()).any() ||
                    (p.array() > (boundary.upperCorner() + margin).array()).any())
                    continue;
                scenes << setting.value << ',' << setting.scenario.name << ',' << jobs[i].trial << ',' << track.id()
                       << ',' << format(t) << ',' << format(p.x()) << ',' << format(p.y()) << '\n';
            }
    }
    return scenes.str();
}
}  // namespace

void BatchFiles::checkOutput(const std::string &directory)
{
    const StagedFolder probe(directory);
}

std::vector<SummaryRow> BatchFiles::write(const std::string &directory, const std::string &parameter,
                                          const TrialBatch &batch, const std::vector<TrialJob> &jobs,
                                          const std::vector<TrialResult> &results)
{
    StagedFolder folder(directory);
    std::vector<std::pair<std::size_t, std::size_t>> positions;
    for (const auto &job : jobs)
        positions.emplace_back(job.setting, job.planner);
    const auto rows = EvalReport::summarise(results);
    writeOutputs(folder, parameter, EvalOptionTable::record(batch.settings().front().options) + batchIdentity(batch),
                 results, positions, rows);
    folder.write("trajectories.csv", trajectoriesText(results));
    folder.write("plans.csv", plansText(results));
    folder.write("scenes.csv", scenesText(batch, jobs, results));
    folder.commit();
    return rows;
}

std::vector<SummaryRow> BatchFiles::merge(const std::vector<std::string> &shards, const std::string &directory)
{
    if (shards.empty())
        throw world::InputError("merge: needs at least one shard folder");
    StagedFolder folder(directory);
    const BatchInformation information = readInformation(shards.front());
    for (std::size_t i = 1; i < shards.size(); ++i)
        requireSameBatch(shards.front(), information.settings, shards[i], readInformation(shards[i]).settings);
    std::vector<PlacedTrial> trials = readTrials(shards, information);
    std::vector<TrialResult> results;
    std::vector<std::pair<std::size_t, std::size_t>> positions;
    LineRanks ranks;
    for (std::size_t i = 0; i < trials.size(); ++i)
    {
        auto &r = trials[i].result;
        const std::string trial = std::to_string(r.trial);
        ranks.trajectory[joinFields({r.sweepValue, r.planner, r.scenario, trial}, 4)] = i;
        ranks.scene.emplace(joinFields({r.sweepValue, r.scenario, trial}, 3), i);
        positions.emplace_back(trials[i].setting, trials[i].planner);
        results.push_back(std::move(r));
    }
    const auto rows = EvalReport::summarise(results);
    writeOutputs(folder, information.parameter, information.settings, results, positions, rows);
    writeMergedLines(folder, shards, ranks);
    folder.commit();
    return rows;
}
}  // namespace stplan::benchmarks
