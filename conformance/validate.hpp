// morphpack-validate: the EXT_morph_pca_compression validator.
//
// Checks a .glb / .gltf against every validity rule of spec/README.md section 6 (R1 .. R25),
// decodes every stream through the decoder's C API (lib/include/morphpack/morphpack.h) and
// compares the decoded data with the accessors. Core glTF checks come from the Khronos
// glTF-Validator (run through node, tools/validate.js), whose messages are merged into the
// same report. The report has glTF-Validator's JSON format (STYLE.md): stable SCREAMING_CASE
// codes, a severity and a JSON pointer per message.
//
// Never throws, never crashes on any input bytes: a file that cannot be parsed is a report with
// a FILE_INVALID error.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mpvalidate {

enum Severity { kError = 0, kWarning = 1, kInfo = 2, kHint = 3 };

// One entry of the code table. `rule` is "R1" .. "R25" for the codes of spec/README.md
// section 6, or empty for the validator's own codes (unreadable file, Khronos validator).
struct CodeInfo {
  const char* code;
  Severity severity;
  const char* rule;
  const char* description;
};

// Every code this validator emits, in rule order; the validator's own codes last.
const std::vector<CodeInfo>& Codes();
const CodeInfo* FindCode(const std::string& code);

struct Message {
  std::string code;
  std::string message;
  int severity = kError;
  std::string pointer;
  int64_t offset = -1;  // Khronos messages about GLB bytes carry an offset instead of a pointer
};

struct Report {
  std::string uri;
  std::string mime_type;
  std::string validator_version;
  std::string validated_at;  // ISO 8601 UTC, ignored by comparisons
  std::vector<Message> messages;
  bool truncated = false;
  // Not part of the JSON report: how often each rule was checked against an object that
  // exercises it (a vertex map present, a fallback accessor compared, a stream decoded...).
  // The conformance test uses it to show each rule has a passing case.
  std::map<std::string, int> checked;

  int Count(int severity) const;
  bool HasCode(const std::string& code) const;
};

struct Options {
  bool khronos = true;          // run the Khronos glTF-Validator through node
  std::string node = "node";    // node executable (searched in PATH when it has no '/')
  std::string khronos_script;   // tools/validate.js; empty: the one of the source tree
  int khronos_timeout_seconds = 120;
  size_t max_messages = 1000;   // beyond this, `truncated` is set
};

// Validates a file on disk (external buffer URIs are resolved beside it).
Report ValidateFile(const std::string& path, const Options& options);

// Validates bytes in memory; `name` is the report's uri and decides .glb vs .gltf by its
// content (GLB magic), `base_dir` resolves external URIs ("" refuses them). The Khronos
// validator needs a file, so it is run only by ValidateFile.
Report ValidateBytes(const std::vector<uint8_t>& bytes, const std::string& name,
                     const std::string& base_dir, const Options& options);

// The report as glTF-Validator JSON (2-space indent).
std::string ReportToJson(const Report& report);

// The code table as Markdown (conformance/CODES.md).
std::string CodesMarkdown();

}  // namespace mpvalidate
