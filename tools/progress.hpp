// A one-line progress display for long commands on stderr: "celkit segment: outline detection (1.4 s)".
// Shown only on a terminal (stdout and stderr both TTYs) and without --quiet; the line is cleared when
// the display goes away, so the summary line that follows stands alone.
#pragma once

#include <chrono>
#include <string>
#include <string_view>

namespace celkit::cli {

class ProgressLine {
public:
    explicit ProgressLine(std::string command);
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    void operator()(std::string_view stage);  // the stage now starting
    void clear();                             // before other output

    // Whether progress is shown at all: a terminal, and --quiet not given.
    static bool enabled();
    static void set_quiet(bool quiet);  // --quiet (celkit.cpp)

private:
    std::string command_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    bool shown_ = false;
};

// One run of a bench's measurement: "celkit bench: 720x576 eigen direct (LDLT), run 2 of 5" on the
// progress line while it lives, cleared when it ends, so the tables a bench prints between its
// measurements stand alone. Created before a run's timer starts (the line costs microseconds).
class BenchStage {
public:
    BenchStage(const std::string& stage, int run, int runs);
    ~BenchStage();
    BenchStage(const BenchStage&) = delete;
    BenchStage& operator=(const BenchStage&) = delete;
};

}  // namespace celkit::cli
