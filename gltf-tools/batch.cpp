// The batch form of pack (batch.hpp).
#include "batch.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

extern char** environ;

namespace mpgltf {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

struct Job {
  std::string input, output;
  std::string out_file, err_file;  // the child's stdout and stderr
  pid_t pid = -1;
  Clock::time_point start;
  int status = -1;
  double seconds = 0;
};

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The output name of an input: its file name with .glb (a folder: its name).
std::string OutputName(const std::string& input) {
  fs::path p(input);
  while (!p.empty() && p.filename().empty()) p = p.parent_path();  // "frames/" -> "frames"
  std::error_code ec;
  const bool dir = fs::is_directory(p, ec);
  return (dir ? p.filename().string() : p.stem().string()) + ".glb";
}

std::string SelfExe() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("morphpack") : exe.string();
}

bool Spawn(const std::string& exe, const std::vector<std::string>& args, Job* job) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, job->out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&fa, 2, job->err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int r = posix_spawn(&job->pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  job->start = Clock::now();
  return r == 0;
}

// The last line of the child's stderr that says what went wrong, without the command prefix.
std::string ErrorOf(const Job& job) {
  std::string err = ReadFile(job.err_file), last;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.find("error") != std::string::npos || last.empty()) last = line;
  const std::string prefix = "morphpack pack: error: ";
  if (last.compare(0, prefix.size(), prefix) == 0) last = last.substr(prefix.size());
  if (WIFSIGNALED(job.status)) return "the packer was killed by signal " + std::to_string(WTERMSIG(job.status)) + (last.empty() ? "" : ": " + last);
  return last.empty() ? "failed with exit status " + std::to_string(WEXITSTATUS(job.status)) : last;
}

}  // namespace

int RunPackBatch(const BatchOptions& o) {
  std::error_code ec;
  std::string dir = o.out_dir;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    std::fprintf(stderr, "morphpack pack: error: %s: exists and is not a folder\n", dir.c_str());
    return 2;
  }
  // Every output name once: two inputs of one name would overwrite each other.
  std::map<std::string, std::string> by_name;
  std::vector<Job> jobs(o.inputs.size());
  for (size_t i = 0; i < o.inputs.size(); ++i) {
    const std::string name = OutputName(o.inputs[i]);
    auto [it, fresh] = by_name.emplace(name, o.inputs[i]);
    if (!fresh) {
      std::fprintf(stderr, "morphpack pack: error: %s and %s would both write %s/%s; pack them into different folders\n",
                   it->second.c_str(), o.inputs[i].c_str(), dir.c_str(), name.c_str());
      return 2;
    }
    jobs[i].input = o.inputs[i];
    jobs[i].output = dir + "/" + name;
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    std::fprintf(stderr, "morphpack pack: error: %s: cannot create the folder\n", dir.c_str());
    return 2;
  }
  char tmpl[] = "/tmp/morphpack-batch-XXXXXX";
  const char* tmp = mkdtemp(tmpl);
  if (!tmp) {
    std::fprintf(stderr, "morphpack pack: error: cannot create a temporary folder\n");
    return 1;
  }
  const std::string exe = SelfExe();
  const unsigned width = o.jobs == 0 ? 1 : o.jobs;
  size_t next = 0, done = 0, running = 0, failed = 0;
  std::map<pid_t, size_t> live;
  const auto batch_start = Clock::now();
  while (done < jobs.size()) {
    while (running < width && next < jobs.size()) {
      Job& j = jobs[next];
      j.out_file = std::string(tmp) + "/" + std::to_string(next) + ".out";
      j.err_file = std::string(tmp) + "/" + std::to_string(next) + ".err";
      std::vector<std::string> args = {exe, "pack", j.input, "-o", j.output, "--json", "--quiet"};
      args.insert(args.end(), o.pack_args.begin(), o.pack_args.end());
      if (Spawn(exe, args, &j)) {
        live[j.pid] = next;
        ++running;
      } else {
        j.status = 127 << 8;  // could not start: reported like a failed child
        ++done;
        ++failed;
        if (!o.quiet) std::fprintf(stderr, "[%zu/%zu] %s: error: cannot start %s\n", done, jobs.size(), j.input.c_str(), exe.c_str());
      }
      ++next;
    }
    if (running == 0) continue;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    auto it = live.find(pid);
    if (it == live.end()) continue;
    Job& j = jobs[it->second];
    live.erase(it);
    --running;
    ++done;
    j.status = status;
    j.seconds = std::chrono::duration<double>(Clock::now() - j.start).count();
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) ++failed;
    if (!o.quiet) {
      if (ok) {
        json r = json::parse(ReadFile(j.out_file), nullptr, false);
        const double bpfv = r.is_object() && r.contains("bpfv") ? r["bpfv"].get<double>() : 0;
        const size_t bytes = r.is_object() && r.contains("bytes") ? r["bytes"].get<size_t>() : 0;
        std::fprintf(stderr, "[%zu/%zu] %s -> %s: %zu bytes, %.3f bpfv, %.1f s\n", done, jobs.size(), j.input.c_str(),
                     j.output.c_str(), bytes, bpfv, j.seconds);
      } else {
        std::fprintf(stderr, "[%zu/%zu] %s: error: %s\n", done, jobs.size(), j.input.c_str(), ErrorOf(j).c_str());
      }
    }
  }
  // The summary: one entry per input, in the order given.
  json files = json::array();
  for (const Job& j : jobs) {
    json f;
    f["input"] = j.input;
    const bool ok = WIFEXITED(j.status) && WEXITSTATUS(j.status) == 0;
    f["ok"] = ok;
    f["seconds"] = j.seconds;
    if (ok) {
      json r = json::parse(ReadFile(j.out_file), nullptr, false);
      f["output"] = j.output;
      if (r.is_object()) {
        for (const char* k : {"bytes", "bpfv", "required", "warnings"})
          if (r.contains(k)) f[k] = r[k];
        json ms = json::array();
        if (r.contains("meshes"))
          for (const auto& m : r["meshes"])
            ms.push_back({{"name", m.value("name", "")}, {"frames", m.value("frames", 0)},
                          {"weldedVertices", m.value("weldedVertices", 0)}, {"basisCount", m.value("basisCount", 0)},
                          {"levelCount", m.value("levelCount", 0)}, {"kgError", m.value("kgError", 0.0)},
                          {"maxError", m.value("maxError", 0.0)}, {"streamBytes", m.value("streamBytes", 0)}});
        f["meshes"] = ms;
      }
    } else {
      f["error"] = ErrorOf(j);
    }
    files.push_back(f);
  }
  for (const Job& j : jobs) {
    std::remove(j.out_file.c_str());
    std::remove(j.err_file.c_str());
  }
  fs::remove_all(tmp, ec);
  const double total = std::chrono::duration<double>(Clock::now() - batch_start).count();
  if (o.json) {
    json s;
    s["outputFolder"] = dir;
    s["files"] = files;
    s["packed"] = jobs.size() - failed;
    s["failed"] = failed;
    s["seconds"] = total;
    std::printf("%s\n", s.dump(2).c_str());
  } else {
    std::printf("%zu of %zu files packed into %s%s (%.1f s)\n", jobs.size() - failed, jobs.size(), dir.c_str(),
                failed ? ", the others failed: see above" : "", total);
  }
  return failed ? 1 : 0;
}

}  // namespace mpgltf
