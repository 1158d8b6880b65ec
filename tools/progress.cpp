// The progress line of long commands (progress.hpp).
#include "progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace celkit::cli {

namespace {

bool& quiet_flag()
{
    static bool quiet = false;
    return quiet;
}

}  // namespace

ProgressLine::ProgressLine(std::string command) : command_(std::move(command)) {}

ProgressLine::~ProgressLine() { clear(); }

bool ProgressLine::enabled()
{
    return !quiet_flag() && ::isatty(STDOUT_FILENO) != 0 && ::isatty(STDERR_FILENO) != 0;
}

void ProgressLine::set_quiet(bool quiet) { quiet_flag() = quiet; }

void ProgressLine::operator()(std::string_view stage)
{
    if (!enabled()) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    // \r and a clear to the end of the line (ESC [K): a shorter stage leaves no tail of the last.
    std::fprintf(stderr, "\r%s: %.*s (%.1f s)\033[K", command_.c_str(), static_cast<int>(stage.size()), stage.data(),
                 s);
    std::fflush(stderr);
    shown_ = true;
}

void ProgressLine::clear()
{
    if (!shown_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    shown_ = false;
}

namespace {

ProgressLine& bench_line()
{
    static ProgressLine line("celkit bench");
    return line;
}

}  // namespace

BenchStage::BenchStage(const std::string& stage, int run, int runs)
{
    bench_line()(stage + ", run " + std::to_string(run) + " of " + std::to_string(runs));
}

BenchStage::~BenchStage() { bench_line().clear(); }

}  // namespace celkit::cli
