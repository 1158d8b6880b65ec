// Slurm scripts (farm_slurm.hpp).
#include "farm_slurm.hpp"

namespace celkit::cli {

std::string shell_quote(const std::string& word)
{
    std::string q = "'";
    for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

namespace {

// The #SBATCH lines every job shares, and the variables its command uses.
std::string header(const FarmPlan& p, const std::string& what, const std::string& job, const std::string& log)
{
    std::string s = "#!/bin/bash\n# " + what + "\n";
    s += "#SBATCH --job-name=" + job + "\n";
    s += "#SBATCH --output=" + p.job_dir + "/logs/" + log + "\n";
    s += "#SBATCH --ntasks=1\n";
    if (!p.partition.empty()) s += "#SBATCH --partition=" + p.partition + "\n";
    return s;
}

std::string variables(const FarmPlan& p)
{
    return "set -euo pipefail\n"
           "CELKIT=" + shell_quote(p.celkit) + "\n"
           "SCENE=" + shell_quote(p.scene) + "\n"
           "CACHE=" + shell_quote(p.cache) + "\n"
           "OUTPUT=" + shell_quote(p.output) + "\n"
           "JOBDIR=" + shell_quote(p.job_dir) + "\n"
           "FIRST=" + std::to_string(p.first) + " LAST=" + std::to_string(p.last) + " CHUNK=" + std::to_string(p.chunk) + "\n";
}

}  // namespace

std::vector<FarmFile> slurm_scripts(const FarmPlan& p)
{
    std::vector<FarmFile> files;
    const std::string chain_job = "celkit-chain-" + p.name, render_job = "celkit-render-" + p.name,
                      finish_job = "celkit-manifest-" + p.name;
    const std::string backend = " --backend " + p.backend;

    std::string chain = header(p, "celkit farm, stage 1 of 3: the animation chain of frames 1-" + std::to_string(p.last) +
                                      " into the cache (sequential; run again, it resumes from what is cached).",
                               chain_job, "chain_%j.log");
    chain += variables(p);
    chain += "echo \"celkit chain: frames 1-$LAST on $(hostname)\"\n";
    chain += "\"$CELKIT\" chain \"$SCENE\" --frames \"1-$LAST\" --cache \"$CACHE\" --extrapolation " + p.extrapolation +
             backend + "\n";
    files.push_back({"chain.sbatch", chain});

    std::string render = header(p, "celkit farm, stage 2 of 3: frames " + std::to_string(p.first) + "-" + std::to_string(p.last) +
                                       " rendered from the cached chain, one array task per chunk of " + std::to_string(p.chunk) +
                                       " frames.\n# A failed chunk alone again: sbatch --array=K render.sbatch (K = (its first frame - " +
                                       std::to_string(p.first) + ") / " + std::to_string(p.chunk) + ")",
                                render_job, "render_%A_%a.log");
    render += "#SBATCH --array=0-" + std::to_string(p.chunks() - 1) +
              (p.max_parallel > 0 ? "%" + std::to_string(p.max_parallel) : std::string()) + "\n";
    if (p.gpus_per_task > 0) render += "#SBATCH --gres=gpu:" + std::to_string(p.gpus_per_task) + "\n";
    render += variables(p);
    render += "TASK=${SLURM_ARRAY_TASK_ID:?submit this script with sbatch (it is a job array)}\n"
              "A=$((FIRST + TASK * CHUNK)); B=$((A + CHUNK - 1)); if [ \"$B\" -gt \"$LAST\" ]; then B=$LAST; fi\n"
              "echo \"celkit render: frames $A-$B (chunk $TASK) on $(hostname)\"\n";
    render += "\"$CELKIT\" render \"$SCENE\" --frames \"$A-$B\" --cache \"$CACHE\" --from-cache --extrapolation " +
              p.extrapolation + " -o \"$OUTPUT\"" + backend + " --record \"$JOBDIR/records/chunk_$TASK.tsv\"\n";
    files.push_back({"render.sbatch", render});

    std::string finish = header(p, "celkit farm, stage 3 of 3: every frame checked, the manifest written (frame, output, "
                                       "sha256, node, seconds).\n# After a chunk was run again alone: sbatch finish.sbatch",
                                finish_job, "manifest_%j.log");
    finish += variables(p);
    finish += "\"$CELKIT\" farm manifest --frames \"$FIRST-$LAST\" -o \"$OUTPUT\" --records \"$JOBDIR/records\" "
              "--manifest \"$JOBDIR/manifest.json\"\n";
    files.push_back({"finish.sbatch", finish});

    std::string submit = "#!/bin/bash\n# Submits the three stages: the render array after the chain (afterok), the manifest after\n"
                         "# every render task (afterok). Prints the job ids.\nset -euo pipefail\ncd " +
                         shell_quote(p.job_dir) + "\n";
    submit += "chain=$(sbatch --parsable chain.sbatch); chain=${chain%%;*}\n"
              "render=$(sbatch --parsable --dependency=afterok:$chain render.sbatch); render=${render%%;*}\n"
              "finish=$(sbatch --parsable --dependency=afterok:$render finish.sbatch); finish=${finish%%;*}\n"
              "echo \"submitted: chain $chain, render array $render (" + std::to_string(p.chunks()) +
              " tasks), manifest $finish\"\n";
    files.push_back({"submit.sh", submit});
    return files;
}

}  // namespace celkit::cli
