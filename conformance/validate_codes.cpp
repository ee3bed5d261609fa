// The validator's code table (validate.hpp): one code per rule of spec/README.md section 6,
// then the validator's own codes. conformance/CODES.md is generated from this table
// (morphpack-validate --list-codes), and tests/test_conformance.cpp checks that its rule codes
// are exactly the "**Rn `CODE`**" items of the spec.
#include <sstream>

#include "validate.hpp"

namespace mpvalidate {

const std::vector<CodeInfo>& Codes() {
  static const std::vector<CodeInfo> codes = {
      {"EXT_NOT_DECLARED", kError, "R1",
       "A mesh has the extension object but EXT_morph_pca_compression is not in extensionsUsed."},
      {"EXT_REQUIRED_WITHOUT_FALLBACK", kError, "R2",
       "An accessor of the decoded form has no bufferView, but the extension is not in "
       "extensionsRequired."},
      {"EXT_PROPERTY_INVALID", kError, "R3",
       "A property of the extension object is missing or has the wrong type or range (JSON "
       "schema)."},
      {"SECTION_VIEW_INVALID", kError, "R4",
       "A section index is not a valid buffer view (or its byte range lies outside its buffer), "
       "or the view has byteStride or target."},
      {"SECTION_VIEW_SHARED", kError, "R5",
       "A section buffer view is named twice by the sections of one or several meshes, or is "
       "also used by an accessor or an image."},
      {"SECTION_COUNT_MISMATCH", kError, "R6", "sections.levels does not have levelCount entries."},
      {"HEADER_MISMATCH", kError, "R7",
       "vertexCount, frameCount, basisCount or levelCount differs from the stream HEADER."},
      {"STEP_MISMATCH", kError, "R8",
       "quantizationStep, read as float32 (rounded to nearest), differs from the HEADER's step."},
      {"PRIMITIVE_COUNT_MISMATCH", kError, "R9",
       "The extension's primitives array and mesh.primitives have different lengths."},
      {"PRIMITIVE_MODE_NOT_TRIANGLES", kError, "R10",
       "A primitive's mode is not TRIANGLES, or its index (or vertex) count is not a multiple "
       "of 3."},
      {"VERTEX_MAP_INVALID", kError, "R11",
       "A vertexMap is not a valid accessor index, or its accessor is not SCALAR unsigned "
       "integer, with a bufferView, not normalized, not sparse, with the primitive's POSITION "
       "count."},
      {"VERTEX_MAP_OUT_OF_RANGE", kError, "R12",
       "A vertex map value is >= vertexCount, or a concatenation map runs past vertexCount."},
      {"TRIANGLE_COUNT_MISMATCH", kError, "R13",
       "The triangle list derived from the primitives (section 4) does not have the HEADER's "
       "triangle count."},
      {"TARGET_LAYOUT_INVALID", kError, "R14",
       "A primitive's POSITION is not VEC3 FLOAT, or it does not have exactly 3K + 3 targets "
       "each with only a VEC3 FLOAT POSITION of the primitive's vertex count."},
      {"CLIP_SAMPLER_INVALID", kError, "R15",
       "A clip names no existing animation sampler, its interpolation is not LINEAR or STEP, "
       "its input count is not the clip's frameCount, or a channel using it does not target "
       "the mesh's weights."},
      {"CLIP_OUTPUT_INVALID", kError, "R16",
       "A clip sampler's output is not SCALAR FLOAT with frameCount * (3K + 3) elements."},
      {"CLIP_RANGE_INVALID", kError, "R17",
       "A clip has frameCount < 1 or firstFrame + frameCount > the extension's frameCount."},
      {"CLIP_DUPLICATE", kError, "R18",
       "An (animation, sampler) pair is listed by two clips, in one mesh or in several."},
      {"WEIGHTS_CHANNEL_UNLISTED", kError, "R19",
       "A weights channel targeting the mesh uses a sampler that is not one of its clips."},
      {"DEFAULT_WEIGHTS_INVALID", kError, "R20",
       "mesh.weights or the weights of a node using the mesh are not the 3K + 3 weights of codec "
       "frame 0 (3K zeros, then -c/D; all zeros in files without decodedForm), or mesh.weights is "
       "missing in a file with decodedForm."},
      {"STREAM_INVALID", kError, "R21",
       "The decoder rejects the stream (Appendix A); the message names the section and gives "
       "the decoder's result code and message."},
      {"MIN_MAX_MISMATCH", kError, "R22",
       "The min or max of a base or target POSITION accessor is missing or is not the bound of "
       "the decoded data."},
      {"FALLBACK_MISMATCH", kError, "R23",
       "An accessor of the decoded form with a bufferView does not hold the decoded form "
       "(targets exactly, base positions and weights within the tolerance of section 10)."},
      {"CONNECTIVITY_LAYOUT_INVALID", kError, "R24",
       "With sections.connectivity, the mesh does not have exactly one primitive, the primitive "
       "has a vertexMap, its POSITION count is not vertexCount, or its indices accessor is "
       "missing, not SCALAR UNSIGNED_INT (UNSIGNED_SHORT when vertexCount <= 65535), has a "
       "bufferView or sparse, or its count is not 3T."},
      {"CONNECTIVITY_MISMATCH", kError, "R25",
       "sections.connectivity is present but the HEADER lacks the connectivity flag (flags bit "
       "0), or the flag is set but sections.connectivity is absent."},
      {"DECODED_ACCESSOR_SPARSE", kError, "R26",
       "An accessor of the decoded form (base or target POSITION, clip output, indices with "
       "sections.connectivity) has sparse."},
      {"STREAM_FEATURES_MISMATCH", kError, "R27",
       "streamFeatures does not name exactly the features the HEADER's flags set (bit 0 "
       "connectivity, bit 1 staticTables)."},
      {"FALLBACK_BUFFER_INVALID", kError, "R28",
       "A buffer's fallback marker has no fallbackByteOffset from 0 to byteLength, or a buffer view "
       "at or after it is used by something other than an accessor of the decoded form."},
      {"DERIVED_BOUNDS_INVALID", kError, "R29",
       "In a file with decodedForm, the box derived from a primitive's base and target POSITION "
       "min/max (base box grown per axis by the largest |min|, |max| of its targets) does not "
       "contain the primitive's decoded positions in every codec frame."},
      {"DECODED_ACCESSOR_SHARED", kError, "R30",
       "An accessor of a compressed mesh's decoded form (base or target POSITION, clip output, "
       "indices with sections.connectivity) or a vertexMap accessor is used by another place "
       "too: another attribute, target, indices, primitive, mesh, sampler, skin or vertexMap."},
      {"EXT_UNUSED", kError, "R31",
       "EXT_morph_pca_compression is in extensionsUsed, but no mesh has the extension object "
       "(a buffer's fallback marker alone does not count)."},
      // The validator's own codes (no rule of the spec).
      {"FILE_INVALID", kError, "",
       "The file cannot be read or parsed: not JSON, not a valid GLB container, nested too "
       "deeply, or its root is not an object."},
      {"GLTF_DATA_INVALID", kError, "",
       "Core glTF data that the extension's checks need is missing or out of range (a buffer "
       "that cannot be loaded, an accessor outside its buffer view, an index out of range); "
       "the checks that need it are skipped."},
      {"DECODED_FORM_LEGACY", kWarning, "",
       "The extension object has no decodedForm: a file of the earlier form (extension version "
       "1), read with c = 0, D = 1, e = 0; the bounds engines derive from its min/max are far "
       "too large. Re-pack it or unpack it."},
      {"KHRONOS_VALIDATOR_SKIPPED", kInfo, "",
       "The Khronos glTF-Validator was not run (node or tools/node/node_modules/gltf-validator "
       "missing, or --no-khronos): core glTF is not checked."},
      {"KHRONOS_VALIDATOR_FAILED", kWarning, "",
       "The Khronos glTF-Validator ran but gave no report (crash or timeout): core glTF is not "
       "checked."},
  };
  return codes;
}

const CodeInfo* FindCode(const std::string& code) {
  for (const CodeInfo& c : Codes())
    if (code == c.code) return &c;
  return nullptr;
}

std::string CodesMarkdown() {
  static const char* kSeverity[] = {"error", "warning", "info", "hint"};
  std::ostringstream o;
  o << "# morphpack-validate codes\n\n"
       "Generated by `morphpack-validate --list-codes` from the validator's code table\n"
       "(conformance/validate_codes.cpp); do not edit. Rules are those of\n"
       "[spec/README.md section 6](../spec/README.md#6-validity-rules). Messages of the Khronos\n"
       "glTF-Validator (core glTF) are merged into the same report under their own codes.\n\n"
       "| code | severity | spec rule | description |\n"
       "|---|---|---|---|\n";
  for (const CodeInfo& c : Codes()) {
    o << "| `" << c.code << "` | " << kSeverity[c.severity] << " | "
      << (c.rule[0] ? c.rule : "- (validator)") << " | " << c.description << " |\n";
  }
  return o.str();
}

}  // namespace mpvalidate
