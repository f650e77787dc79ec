#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "stplan/world/MovingObstacles.h"

namespace stplan::scenarios
{
/** \brief Reads a pedestrian sequence in the ETH/UCY plain-text layout (data/eth_ucy/README.md) into ground-truth
    tracks.

    A line is `frame pedestrian_id x y`, separated by tabs or spaces, positions in m; CR-LF or LF line ends; blank
    lines are skipped. A frame is an integer or a decimal (`780`, `10.0`); an id is a whole number, usually written
    as a decimal (`1.0`). Anything else (a wrong number of fields, a field that is not a finite number, an id that is
    not a whole number, a second line for the same pedestrian and frame, a value out of its range below) throws
    stplan::world::InputError("FILE:LINE: reason"); a file that cannot be opened throws world::InputError("FILE: cannot
   open") and a file without observations world::InputError("FILE: no observations").

    Ranges (InputLimits): |frame| <= 1e9; the id is an int; |x|, |y| <= 1e6 m; a line's time (below) <= 1e7 s; a
    pedestrian's speed between two of its lines <= 1e4 m/s. Expansion: at most 10,000 pedestrians, 1 million
    resampled samples and 64 MiB per file (world::InputError("FILE: ...") naming the limit; the shipped files need at
   most 434, 86,422 and 0.9 MB).

    Timing: the frame step is the most common positive difference between consecutive distinct frames (10 in every
    shipped file; larger steps are gaps), and a line's time is (frame - first frame) / frame step * period, in s.
    A pedestrian is present from its first to its last line, linearly interpolated across holes. Each track is
    resampled at sampleRate on the global grid k / sampleRate, plus its exact first and last annotation times (so
    presence is exact); positions between annotations are linear interpolation. Every track's radius is
    Options::radius. */
class EthUcyReader
{
public:
    /** \brief How to read a file. */
    struct Options
    {
        /** Time between consecutive annotations (one frame step), s; 0.4 for the 25 fps ETH/UCY videos, 0.667
            for biwi_eth (see data/eth_ucy/README.md). In [1e-3, 1e3]. */
        double period{0.4};
        /** Rate of the linear resampling, Hz. Positive, at most 1e3. */
        double sampleRate{10.0};
        /** Radius of every track: the centre-to-centre safe distance, m. In [1e-6, 1e6]. */
        double radius{0.4};
    };

    /** \brief One line of a file. */
    struct Annotation
    {
        /** The frame number as written. */
        double frame{0.0};
        /** The pedestrian's id. */
        int id{0};
        /** Position, m. */
        Eigen::Vector2d position{0.0, 0.0};
        /** 1-based line number in the file. */
        std::size_t line{0};
    };

    /** \brief Checks the options: throws stplan::world::SettingError naming the setting "period" for a bad period and
        "safe_distance" for a bad radius, and stplan::world::Exception for a bad sample rate. */
    explicit EthUcyReader(const Options &options);
    /** \brief A reader with the default options (0.4 s per annotation, 10 Hz, 0.4 m). */
    EthUcyReader() : EthUcyReader(Options()) {}

    /** \brief The options this reader was built with. */
    const Options &options() const { return options_; }

    /** \brief Parses and checks the lines of a file; the annotations come in file order. Throws
       stplan::world::InputError as described above (repeated pedestrian-frame pairs are found by resample()). */
    std::vector<Annotation> parse(const std::string &path) const;

    /** \brief Turns annotations (as from parse()) into resampled tracks, ordered by pedestrian id. source names
        the file in error messages: world::InputError("SOURCE: no observations") for an empty list,
        world::InputError("SOURCE:LINE: ...") for a second annotation of a pedestrian at the same frame, a time beyond
       1e7 s or a speed beyond 1e4 m/s, and world::InputError("SOURCE: ...") for more than 10,000 pedestrians or when
       the tracks would need more than 1 million samples. */
    world::MovingObstacles resample(const std::vector<Annotation> &annotations,
                                    const std::string &source = "input") const;

    /** \brief parse() followed by resample(). */
    world::MovingObstacles read(const std::string &path) const;

    /** \brief The most common positive difference between consecutive distinct frames (frame numbers, not s), the
        smaller one on a tie; 1 when there is only one distinct frame. Differences equal to within 1e-9 relative
        count as one. */
    static double frameStep(const std::vector<Annotation> &annotations);

private:
    Options options_;
};
}  // namespace stplan::scenarios
