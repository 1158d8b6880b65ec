// The Slurm scripts of `celkit farm slurm` (README, "Rendering on a farm"): plain sbatch files a TD can
// read and edit. chain.sbatch runs the chain stage; render.sbatch is a job array, one task per chunk of
// frames, each running the render stage from the cache; finish.sbatch checks every frame and writes the
// manifest; submit.sh submits the three with afterok dependencies. Every path in them is absolute, so
// they run from any directory of a shared filesystem.
#pragma once

#include <string>
#include <vector>

namespace celkit::cli {

struct FarmPlan {
    std::string celkit;     // the executable, absolute
    std::string scene;      // absolute
    std::string cache;      // absolute
    std::string output;     // absolute pattern with one %d conversion
    std::string job_dir;    // absolute: the scripts, logs/, records/, manifest.json
    std::string name;       // the job names' suffix (the scene's stem)
    int first = 1, last = 1, chunk = 1;
    std::string partition;  // empty: the cluster's default
    int gpus_per_task = 0;
    int max_parallel = 0;   // 0: as many render tasks at once as the cluster runs
    std::string backend = "auto";
    std::string extrapolation = "harmonic";
    int chunks() const { return (last - first + chunk) / chunk; }
};

struct FarmFile {
    std::string name;  // relative to the job directory
    std::string text;
};

// chain.sbatch, render.sbatch, finish.sbatch and submit.sh.
std::vector<FarmFile> slurm_scripts(const FarmPlan& plan);

// A word for a POSIX shell: single-quoted, with embedded single quotes escaped.
std::string shell_quote(const std::string& word);

}  // namespace celkit::cli
