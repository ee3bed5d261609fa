// The Khronos glTF-Validator, run through node (tools/validate.js), and the merge of its
// messages into the report (validate.hpp). Missing node or validator: one INFO message.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "validate.hpp"

#ifndef MORPHPACK_SOURCE_DIR
#define MORPHPACK_SOURCE_DIR "."
#endif

namespace mpvalidate {

namespace {

bool IsFile(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
bool IsDir(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string FindExecutable(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  size_t begin = 0;
  while (begin <= p.size()) {
    size_t end = p.find(':', begin);
    if (end == std::string::npos) end = p.size();
    std::string candidate = p.substr(begin, end - begin) + "/" + name;
    if (end > begin && access(candidate.c_str(), X_OK) == 0 && IsFile(candidate)) return candidate;
    begin = end + 1;
  }
  return "";
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void Note(Report* report, const char* code, int severity, const std::string& text) {
  Message m;
  m.code = code;
  m.severity = severity;
  m.message = text;
  report->messages.push_back(m);
}

// The runner of an installed morphpack-validate: PREFIX/bin/morphpack-validate looks for
// PREFIX/share/morphpack/validate.cjs (installed with node/node_modules/gltf-validator beside it;
// .cjs so that node reads it as CommonJS whatever package.json is above the prefix).
std::string InstalledScript() {
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return "";
  std::filesystem::path script = exe.parent_path().parent_path() / "share" / "morphpack" / "validate.cjs";
  return IsFile(script.string()) ? script.string() : "";
}

}  // namespace

void RunKhronos(const std::string& path, const Options& options, Report* report,
                std::string* version) {
  std::string script = options.khronos_script;
  if (script.empty() && std::getenv("MORPHPACK_KHRONOS_SCRIPT")) script = std::getenv("MORPHPACK_KHRONOS_SCRIPT");
  if (script.empty()) script = InstalledScript();
  if (script.empty()) script = std::string(MORPHPACK_SOURCE_DIR) + "/tools/validate.js";
  std::string dir = script.substr(0, script.find_last_of('/') == std::string::npos ? 0 : script.find_last_of('/'));
  if (dir.empty()) dir = ".";
  const std::string node = FindExecutable(options.node);
  if (node.empty()) {
    Note(report, "KHRONOS_VALIDATOR_SKIPPED", kInfo, "node ('" + options.node + "') is not installed: core glTF is not checked");
    return;
  }
  if (!IsFile(script) || !IsDir(dir + "/node/node_modules/gltf-validator")) {
    Note(report, "KHRONOS_VALIDATOR_SKIPPED", kInfo,
         "the Khronos glTF-Validator (" + dir + "/node/node_modules/gltf-validator, scripts/setup.sh) is not installed: core glTF is not checked");
    return;
  }
  std::string command = "timeout -k 5 " + std::to_string(options.khronos_timeout_seconds) + " " +
                        Quote(node) + " " + Quote(script) + " " + Quote(path) + " 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  if (pipe) {
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
    pclose(pipe);
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(out);
  } catch (const std::exception&) {
    Note(report, "KHRONOS_VALIDATOR_FAILED", kWarning, "the Khronos glTF-Validator gave no report (crash or timeout): core glTF is not checked");
    return;
  }
  if (!j.is_object() || !j.contains("issues") || !j["issues"].is_object() ||
      !j["issues"].contains("messages") || !j["issues"]["messages"].is_array()) {
    Note(report, "KHRONOS_VALIDATOR_FAILED", kWarning, "the Khronos glTF-Validator's output is not a report");
    return;
  }
  if (j.contains("validatorVersion") && j["validatorVersion"].is_string()) *version = j["validatorVersion"].get<std::string>();
  // Messages about external resources name them by absolute path; the report names them
  // relative to the file, so that it does not depend on where the file lies.
  std::string abs_dir;
  try {
    abs_dir = std::filesystem::absolute(path).lexically_normal().parent_path().string() + "/";
  } catch (const std::exception&) {
  }
  auto relative = [&](std::string text) {
    for (size_t at; abs_dir.size() > 1 && (at = text.find(abs_dir)) != std::string::npos;)
      text.erase(at, abs_dir.size());
    return text;
  };
  for (const auto& m : j["issues"]["messages"]) {
    Message msg;
    if (m.contains("code") && m["code"].is_string()) msg.code = m["code"].get<std::string>();
    if (m.contains("message") && m["message"].is_string()) msg.message = relative(m["message"].get<std::string>());
    if (m.contains("severity") && m["severity"].is_number_integer()) msg.severity = m["severity"].get<int>();
    if (m.contains("pointer") && m["pointer"].is_string()) msg.pointer = m["pointer"].get<std::string>();
    if (m.contains("offset") && m["offset"].is_number_integer()) msg.offset = m["offset"].get<int64_t>();
    report->messages.push_back(msg);
  }
  if (j["issues"].contains("truncated") && j["issues"]["truncated"].is_boolean())
    report->truncated = j["issues"]["truncated"].get<bool>();
}

}  // namespace mpvalidate
