// The viewer saves its scene with save_scene (core/scene.hpp: write_file_atomic, rename into place).
// A process killed with SIGKILL at any moment of a save leaves the file whole: the old scene or the
// new one, never a mix or a truncated file; the next save removes the dead writer's temporary.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "celkit/core/error.hpp"
#include "celkit/core/scene.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

// A scene whose text takes some time to write: `n` scribbles of 50 points each.
std::string scene_text(int n, const char* colour)
{
    std::string s = R"({"frames": ["f.png"], "labels": [{"name": "ink", "color": ")" + std::string(colour) +
                    R"("}], "scribbles": [)";
    for (int i = 0; i < n; ++i) {
        s += i ? ", " : "";
        s += R"({"label": "ink", "points": [)";
        for (int k = 0; k < 50; ++k) s += (k ? ", [" : "[") + std::to_string(k) + ", " + std::to_string(i % 100) + "]";
        s += "]}";
    }
    return s + "]}";
}

TEST(SceneSave, SurvivesAKillDuringTheSave)
{
    const fs::path dir = fs::path(::testing::TempDir()) / ("celkit_save_kill_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "f.png") << "x";  // named by the scenes; loading them checks it exists
    const Scene old_scene = parse_scene(scene_text(3, "#000000"), dir);
    const Scene new_scene = parse_scene(scene_text(4000, "#ffffff"), dir);  // about 2 MB of JSON
    save_scene(old_scene, dir / "scene.json");
    for (int delay_ms : {0, 2, 5, 11, 23}) {
        SCOPED_TRACE(delay_ms);
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {  // saves the new scene over and over until killed
            for (;;) save_scene(new_scene, dir / "scene.json");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        ::kill(child, SIGKILL);
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        const Scene back = load_scene(dir / "scene.json");  // whole, one of the two
        EXPECT_TRUE(back.scribbles.size() == old_scene.scribbles.size() ||
                    back.scribbles.size() == new_scene.scribbles.size())
            << back.scribbles.size();
        save_scene(old_scene, dir / "scene.json");  // and the next save cleans up after the dead one
        for (const auto& e : fs::directory_iterator(dir))
            EXPECT_EQ(e.path().filename().string().find(".tmp-" + std::to_string(child)), std::string::npos)
                << e.path();
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
