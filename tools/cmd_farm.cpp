// `celkit farm slurm ...` writes (and with --submit submits) the Slurm jobs of a sequence render;
// `celkit farm manifest ...` is their last job: every frame checked, the manifest written. See
// farm_slurm.hpp and the README, "Rendering on a farm".
#include <openssl/evp.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "bundled.hpp"
#include "commands.hpp"
#include "farm_slurm.hpp"
#include "frame_range.hpp"
#include "frame_records.hpp"

namespace celkit::cli {

namespace {

namespace fs = std::filesystem;

struct SlurmOptions {
    std::string scene, frames, output, cache, dir = "celkit-farm", partition, backend = "auto", name;
    ChainChoice chain;
    int chunk = 10, gpus_per_task = 0, max_parallel = 0;
    bool submit = false;
};

struct ManifestOptions {
    std::string frames, output, records, manifest;
};

std::string self_path()
{
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw IoError("cannot find this executable's path (/proc/self/exe): " + ec.message());
    return p.string();
}

void write_text(const fs::path& file, const std::string& text)
{
    io::write_file_atomic(file, std::as_bytes(std::span(text.data(), text.size())));
}

int run_slurm(const SlurmOptions& o)
{
    if (o.output.empty()) throw InvalidArgument("-o: give the frames' pattern, e.g. out/frame_%03d.png");
    if (check_pattern(o.output) != 1)
        throw InvalidArgument("-o " + o.output + ": the frames need a pattern with one %d, e.g. out/frame_%03d.png");
    const io::FileFormat format = io::format_from_path(o.output);
    if (format != io::FileFormat::png && format != io::FileFormat::exr)
        throw IoError(o.output + ": the frames are written as .png or .exr");
    if (o.cache.empty()) throw InvalidArgument("--cache: the farm's render tasks read the chain from a shared cache directory");
    const std::string scene_file = o.scene.empty() ? sample_scene().string() : o.scene;
    const Scene scene = load_scene(scene_file);  // refuses a bad scene before anything is written
    const int n = static_cast<int>(scene.frames.size());
    const auto [first, last] = o.frames.empty() ? std::pair{1, n} : parse_range("--frames", o.frames, n);
    FarmPlan p;
    p.celkit = self_path();
    p.scene = fs::absolute(scene_file).lexically_normal().string();
    p.cache = fs::absolute(o.cache).lexically_normal().string();
    p.output = fs::absolute(o.output).lexically_normal().string();
    p.job_dir = fs::absolute(o.dir).lexically_normal().string();
    // A shot's scene is often DIR/scene.json: then the directory names it.
    const fs::path scene_path = fs::absolute(scene_file).lexically_normal();
    p.name = !o.name.empty() ? o.name
             : scene_path.stem() == "scene" && scene_path.has_parent_path() ? scene_path.parent_path().filename().string()
                                                                             : scene_path.stem().string();
    if (p.name.empty() || p.name.find_first_of(" \t\n'\"\\$`") != std::string::npos)
        throw InvalidArgument("--name '" + p.name + "': the job names' suffix needs a word without spaces or quotes");
    p.first = first, p.last = last, p.chunk = o.chunk;
    p.partition = o.partition, p.gpus_per_task = o.gpus_per_task, p.max_parallel = o.max_parallel;
    p.backend = o.backend, p.extrapolation = o.chain.extrapolation;
    if (fs::exists(p.job_dir) && !fs::is_directory(p.job_dir)) throw IoError(o.dir + ": --dir needs a directory");
    fs::create_directories(fs::path(p.job_dir) / "logs");
    fs::create_directories(fs::path(p.job_dir) / "records");
    for (const FarmFile& f : slurm_scripts(p)) {
        const fs::path file = fs::path(p.job_dir) / f.name;
        write_text(file, f.text);
        fs::permissions(file, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
    }
    std::printf("%s: chain.sbatch (frames 1-%d), render.sbatch (%d tasks of %d frames: %d-%d), finish.sbatch, submit.sh\n",
                p.job_dir.c_str(), last, p.chunks(), p.chunk, first, last);
    if (!o.submit) {
        std::printf("submit with: bash %s\n", shell_quote(p.job_dir + "/submit.sh").c_str());
        return 0;
    }
    std::fflush(stdout);
    if (std::system("command -v sbatch > /dev/null 2>&1") != 0)
        throw IoError("--submit: sbatch is not on PATH (the scripts are written; submit them where Slurm runs)");
    const int rc = std::system(("bash " + shell_quote(p.job_dir + "/submit.sh")).c_str());
    if (rc != 0) throw IoError("--submit: " + p.job_dir + "/submit.sh failed (sbatch's message is above)");
    return 0;
}

std::string sha256_of(const fs::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw IoError(file.string() + ": cannot be read");
    std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
    if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw Error("sha256: OpenSSL failed to start");
    std::array<char, 1 << 16> buf;
    while (in) {
        in.read(buf.data(), buf.size());
        if (in.gcount() > 0) EVP_DigestUpdate(ctx.get(), buf.data(), static_cast<std::size_t>(in.gcount()));
    }
    if (in.bad()) throw IoError(file.string() + ": read failed");
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    EVP_DigestFinal_ex(ctx.get(), digest, &len);
    static const char* hex = "0123456789abcdef";
    std::string s;
    for (unsigned int i = 0; i < len; ++i) s += hex[digest[i] >> 4], s += hex[digest[i] & 15];
    return s;
}

int run_manifest(const ManifestOptions& o)
{
    if (check_pattern(o.output) != 1) throw InvalidArgument("-o " + o.output + ": the frames' pattern needs one %d");
    const auto [first, last] = parse_range("--frames", o.frames, 1000000000);
    // The latest record of each frame (a chunk run again replaces its own file; a frame rendered twice
    // by two files keeps the later).
    std::map<int, FrameRecord> latest;
    if (!o.records.empty()) {
        if (!fs::is_directory(o.records)) throw IoError(o.records + ": --records needs the directory of the render tasks' records");
        std::vector<fs::path> files;
        for (const fs::directory_entry& e : fs::directory_iterator(o.records))
            if (e.is_regular_file() && e.path().extension() == ".tsv") files.push_back(e.path());
        std::sort(files.begin(), files.end());
        for (const fs::path& f : files)
            for (FrameRecord& r : read_records(f)) {
                auto it = latest.find(r.frame);
                if (it == latest.end() || it->second.finished <= r.finished) latest[r.frame] = std::move(r);
            }
    }
    std::vector<int> missing;
    for (int k = first; k <= last; ++k)
        if (!fs::is_regular_file(frame_name(o.output, k))) missing.push_back(k);
    if (!missing.empty())
        throw IoError("frame" + std::string(missing.size() > 1 ? "s " : " ") + frame_list(missing) + " of " +
                      std::to_string(first) + "-" + std::to_string(last) + " missing (" + frame_name(o.output, missing.front()) +
                      "): run their render chunks again (sbatch --array=K render.sbatch), then this");
    nlohmann::json frames = nlohmann::json::array();
    for (int k = first; k <= last; ++k) {
        const fs::path out = fs::absolute(frame_name(o.output, k)).lexically_normal();
        nlohmann::json f{{"frame", k}, {"output", out.string()}, {"sha256", sha256_of(out)}};
        const auto it = latest.find(k);
        f["node"] = it != latest.end() ? it->second.node : "";
        f["seconds"] = it != latest.end() ? it->second.seconds : 0.0;
        f["device"] = it != latest.end() ? it->second.device : "";
        f["finished"] = it != latest.end() ? it->second.finished : "";
        frames.push_back(std::move(f));
    }
    const nlohmann::json manifest{{"frames", frames}, {"first", first}, {"last", last}, {"pattern", o.output}};
    const std::string text = manifest.dump(2) + "\n";
    if (!o.manifest.empty()) write_text(o.manifest, text);
    else std::fwrite(text.data(), 1, text.size(), stdout);
    std::fprintf(stderr, "celkit farm manifest: frames %d-%d all present (%zu with a render record)%s%s\n", first, last,
                 latest.size(), o.manifest.empty() ? "" : "; written to ", o.manifest.c_str());
    return 0;
}

}  // namespace

Command add_farm_command(CLI::App& app)
{
    CLI::App* farm = app.add_subcommand("farm", "Render a sequence on a farm: Slurm jobs, and the manifest of their frames");
    farm->require_subcommand(1);
    auto s = std::make_shared<SlurmOptions>();
    CLI::App* slurm = farm->add_subcommand("slurm", "Write (and with --submit submit) the Slurm jobs of a sequence render");
    slurm->add_option("scene", s->scene, "scene file (.json); default: the bundled sample");
    slurm->add_option("--frames", s->frames, "frames A-B; default all");
    slurm->add_option("--chunk", s->chunk, "frames per render task")->check(CLI::Range(1, 1000000))->capture_default_str();
    slurm->add_option("-o,--output", s->output, "the frames: a pattern like /shared/out/frame_%03d.png (or .exr)")->required();
    slurm->add_option("--cache", s->cache, "the chain's cache directory, on a filesystem every node sees")->required();
    slurm->add_option("--dir", s->dir, "where the scripts, logs/, records/ and manifest.json go (shared too)")->capture_default_str();
    slurm->add_option("--name", s->name, "the job names' suffix: celkit-chain-NAME, ... (default: the scene's stem, or its "
                                         "directory's name for DIR/scene.json)");
    slurm->add_option("--partition", s->partition, "the partition of every job (default: the cluster's)");
    slurm->add_option("--gpus-per-task", s->gpus_per_task, "GPUs per render task (--gres=gpu:G)")->check(CLI::Range(0, 64));
    slurm->add_option("--max-parallel", s->max_parallel, "at most this many render tasks at once (the array's %K; 0: no limit)")
        ->check(CLI::Range(0, 100000));
    slurm->add_option("--backend", s->backend, "the stages' --backend: auto, cpu or gpu")
        ->check(CLI::IsMember({"auto", "cpu", "gpu"}))
        ->capture_default_str();
    s->chain.add_option(*slurm);
    slurm->add_flag("--submit", s->submit, "submit the jobs now (sbatch must be on PATH)");
    slurm->footer(
        "Writes chain.sbatch (celkit chain: the animation chain into --cache), render.sbatch (a job array:\n"
        "celkit render --from-cache of one chunk per task, after the chain), finish.sbatch (celkit farm\n"
        "manifest, after every chunk) and submit.sh, which submits them with afterok dependencies. Logs:\n"
        "DIR/logs/, one file per task. A failed chunk alone again: sbatch --array=K DIR/render.sbatch.");
    auto m = std::make_shared<ManifestOptions>();
    CLI::App* manifest = farm->add_subcommand("manifest", "Check every frame of a range exists and write its manifest");
    manifest->add_option("--frames", m->frames, "frames A-B")->required();
    manifest->add_option("-o,--output", m->output, "the frames' pattern, as given to render")->required();
    manifest->add_option("--records", m->records, "the directory of the render tasks' --record files (node, time)");
    manifest->add_option("--manifest", m->manifest, "write the manifest (JSON) here, atomically; default stdout");
    manifest->footer("The manifest lists per frame: output, sha256, node, seconds, device and when it finished.\n"
                     "A missing frame fails the command (exit 1) and writes nothing.");
    return {farm, [farm, slurm, s, m] { return slurm->parsed() ? run_slurm(*s) : run_manifest(*m); }};
}

}  // namespace celkit::cli
