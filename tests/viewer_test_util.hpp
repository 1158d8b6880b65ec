// What the viewer's end-to-end tests share (test_viewer.cpp, test_viewer_compose.cpp): running a
// command, the viewer under Xvfb with validation on, and a fixture with a temporary directory.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace celkit::test {

inline int run(const std::string& command) { return std::system(command.c_str()); }

// xvfb-run with the validation layer on; the display search starts at a number of this process's own,
// so test processes that ctest runs side by side do not race for the same display. Under the ASan
// preset, LeakSanitizer reports 112 bytes that the window-system path of the Vulkan driver allocates
// in a library unloaded before exit (an "unknown module" no suppression can name): leak checking is
// off for the viewer process only; address and UB checks stay on, and every other test checks leaks.
inline std::string xvfb()
{
    return "CELKIT_VALIDATION=1 ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 xvfb-run -a -n " +
           std::to_string(100 + ::getpid() % 800) + " -s '-screen 0 1920x1200x24' ";
}

class Viewer : public ::testing::Test {
protected:
    void SetUp() override
    {
        dir_ = std::filesystem::path(::testing::TempDir()) / ("celkit_viewer_" + std::to_string(::getpid()));
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { if (!std::getenv("CELKIT_KEEP")) std::filesystem::remove_all(dir_); }
    std::string log(const char* name) const { return " > " + (dir_ / name).string() + " 2>&1"; }
    std::string text_of(const char* name) const
    {
        std::ifstream in(dir_ / name);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    }
    // Runs `command` (a program and its arguments, without single quotes) under xvfb(), its output to
    // dir_/LOG; the program's own exit status (as std::system gives it), not xvfb-run's: xvfb-run's
    // clean-up of its temporary directory once failed in CI after the viewer had exited 1, and
    // xvfb-run then exits 5. -1 when the program never ran (Xvfb did not start).
    int run_in_xvfb(const std::string& command, const char* log_name) const
    {
        EXPECT_EQ(command.find('\''), std::string::npos) << command;
        const std::filesystem::path status = dir_ / "xvfb_status.txt";
        std::filesystem::remove(status);
        const int xvfb_run = run(xvfb() + "sh -c '" + command + "; echo $? > " + status.string() + "'" + log(log_name));
        std::ifstream in(status);
        int code = -1;
        if (!(in >> code)) {
            ADD_FAILURE() << "the program did not run under xvfb-run (status " << xvfb_run << "): " << text_of(log_name);
            return -1;
        }
        return code << 8;
    }
    std::filesystem::path dir_;
};

}  // namespace celkit::test
