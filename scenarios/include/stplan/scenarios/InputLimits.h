#pragma once

#include <cstddef>

namespace stplan::scenarios
{
/** \brief The ranges every numeric value of a scenario file must lie in, and how much one input may expand to.

    The readers (EthUcyReader, YamlScenarioReader) check every value as they parse it and throw
    stplan::world::InputError("FILE:LINE: ...") naming the value, the range and its unit; the scenario settings
    (ScenarioCatalog, SimulationGenerator) throw stplan::world::SettingError naming the setting. The ranges keep every
    product the planners form (position + velocity x time, distance / speed) finite, far from overflow, and leave
    room of at least 10x around everything shipped: the seven ETH/UCY sequences have |x|, |y| <= 16 m, speeds <= 4
    m/s, at most 773 s, 434 pedestrians, 86,422 samples at 10 Hz and 0.9 MB; the simulation sweeps go to 60
    obstacles, speed and v_max 2.6 m/s and 86,400 s. */
struct InputLimits
{
    /** Largest |x| or |y| of a position (m): obstacle and robot positions, boundary corners and centre, polygon
        vertices. */
    static constexpr double MAX_COORDINATE = 1e6;
    /** Range of a positive length (m): radii, safe distances, the boundary circle's radius, a polygon margin (which
        may also be 0) and the simulation's size. */
    static constexpr double MIN_LENGTH = 1e-6;
    static constexpr double MAX_LENGTH = 1e6;
    /** Largest |t| of a time (s): appear, disappear, duration, trial_time, and an ETH/UCY line's time
        (frame - first frame) / frame step x period. */
    static constexpr double MAX_TIME = 1e7;
    /** Largest speed (m/s): an obstacle's velocity per axis (YAML), a pedestrian's speed between two lines of
        its track (ETH/UCY), the simulation's speed_max and the robot's v_max. */
    static constexpr double MAX_SPEED = 1e4;
    /** Smallest v_max (m/s): a slower robot would need more than MAX_TIME to cross the workspace. */
    static constexpr double MIN_V_MAX = 1e-3;
    /** Largest |frame| of an ETH/UCY line (the shipped files go to 18,060). */
    static constexpr double MAX_FRAME = 1e9;
    /** Range of an ETH/UCY period (s per annotation; the settings `period`) and sample rate (Hz). */
    static constexpr double MIN_PERIOD = 1e-3;
    static constexpr double MAX_PERIOD = 1e3;
    static constexpr double MAX_SAMPLE_RATE = 1e3;

    /** Largest input file, bytes (64 MiB); reading stops there, so a device or pipe that never ends is refused. */
    static constexpr std::size_t MAX_FILE_BYTES = std::size_t{64} << 20;
    /** Most tracks (pedestrians or obstacles) one input may hold. */
    static constexpr std::size_t MAX_TRACKS = 10000;
    /** Most samples the resampled tracks of one ETH/UCY input may hold together (about 24 MB; 11x the 86,422 of
     * students001 at 10 Hz). */
    static constexpr std::size_t MAX_SAMPLES = 1000000;
    /** Most vertices the static polygons of one YAML input may hold together. */
    static constexpr std::size_t MAX_POLYGON_VERTICES = 100000;
};
}  // namespace stplan::scenarios
