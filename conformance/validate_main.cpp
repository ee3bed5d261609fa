// morphpack-validate FILE... [--json] [-o REPORT.json]: the EXT_morph_pca_compression
// validator (validate.hpp). Exit status 0: no errors; 1: some file has errors; 2: usage error.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "validate.hpp"

namespace {

const char* kUsage =
    "usage: morphpack-validate FILE... [--json] [-o REPORT.json] [options]\n"
    "       morphpack-validate --list-codes\n"
    "\n"
    "Checks .glb/.gltf files against the validity rules of EXT_morph_pca_compression\n"
    "(spec/README.md section 6), decodes every stream, and merges the Khronos glTF-Validator's\n"
    "core glTF messages (node tools/validate.js) into one glTF-Validator JSON report.\n"
    "\n"
    "  --json              print the report(s) as JSON (an array for several files)\n"
    "  -o, --out FILE      also write the JSON report(s) to FILE\n"
    "  --no-khronos        do not run the Khronos glTF-Validator\n"
    "  --node PATH         node executable (default: node in PATH)\n"
    "  --khronos-script P  the Khronos runner (default: share/morphpack/validate.js of the\n"
    "                      installation, else tools/validate.js of the source tree)\n"
    "  --version           print the version\n"
    "  --list-codes        print the code table (conformance/CODES.md) and exit\n"
    "\n"
    "Exit status: 0 no errors, 1 errors found, 2 usage error.\n";

const char* kSeverity[] = {"error", "warning", "info", "hint"};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  bool json = false;
  std::string out;
  mpvalidate::Options options;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](std::string* dst) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "morphpack-validate: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      *dst = argv[++i];
    };
    if (a == "--json") json = true;
    else if (a == "-o" || a == "--out") value(&out);
    else if (a == "--no-khronos") options.khronos = false;
    else if (a == "--node") value(&options.node);
    else if (a == "--khronos-script") value(&options.khronos_script);
    else if (a == "--list-codes") {
      std::fputs(mpvalidate::CodesMarkdown().c_str(), stdout);
      return 0;
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--version") {
      std::printf("morphpack-validate %s\n", MORPHPACK_VERSION);
      return 0;
    } else if (a.size() > 1 && a[0] == '-') {
      std::fprintf(stderr, "morphpack-validate: unknown option %s\n%s", a.c_str(), kUsage);
      return 2;
    } else files.push_back(a);
  }
  if (files.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  bool errors = false;
  std::string all;
  for (size_t f = 0; f < files.size(); ++f) {
    mpvalidate::Report r = mpvalidate::ValidateFile(files[f], options);
    errors = errors || r.Count(mpvalidate::kError) > 0;
    std::string j = mpvalidate::ReportToJson(r);
    if (files.size() > 1) {
      // Indent the object into an array.
      std::string ind;
      for (size_t i = 0; i < j.size(); ++i) {
        ind += j[i];
        if (j[i] == '\n' && i + 1 < j.size()) ind += "  ";
      }
      while (!ind.empty() && ind.back() == '\n') ind.pop_back();
      all += (f == 0 ? "[\n  " : ",\n  ") + ind;
      if (f + 1 == files.size()) all += "\n]\n";
    } else {
      all = j;
    }
    if (!json) {
      std::printf("%s: %d errors, %d warnings, %d infos, %d hints\n", files[f].c_str(),
                  r.Count(mpvalidate::kError), r.Count(mpvalidate::kWarning), r.Count(mpvalidate::kInfo),
                  r.Count(mpvalidate::kHint));
      for (const auto& m : r.messages)
        std::printf("  %-7s %s %s: %s\n", kSeverity[m.severity >= 0 && m.severity < 4 ? m.severity : 0],
                    m.code.c_str(), m.pointer.empty() ? (m.offset >= 0 ? ("@" + std::to_string(m.offset)).c_str() : "/") : m.pointer.c_str(),
                    m.message.c_str());
    }
  }
  if (json) std::fputs(all.c_str(), stdout);
  if (!out.empty()) {
    std::ofstream o(out, std::ios::binary);
    o << all;
    if (!o) {
      std::fprintf(stderr, "morphpack-validate: cannot write %s\n", out.c_str());
      return 2;
    }
  }
  return errors ? 1 : 0;
}
