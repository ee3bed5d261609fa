// Loading and saving glTF with tinygltf, and checked access to accessor data.
//
// Everything that comes from a file is range-checked here (STYLE.md: "range-check everything
// that comes from a file"): accessor and buffer view indices, offsets, strides, counts, finite
// floats. Errors name the file and the glTF object at fault ("in.glb: accessors[7]: ...").
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "morphpack/types.hpp"

namespace mpgltf {

using morphpack::Status;
using morphpack::StatusCode;

inline Status Err(StatusCode code, const std::string& message) {
  return Status::Error(code, message);
}

// A loaded glTF. Image bytes are never decoded: images stored by URI (files or data URIs) are
// moved into buffer views at load time, so saving writes their original bytes back.
struct Document {
  tinygltf::Model model;
  std::string path;  // the file it came from, for messages
  // The file's JSON as written (tinygltf's Values drop empty arrays and objects, so extension
  // objects of this project are read from here).
  nlohmann::ordered_json json;
  std::vector<std::string> warnings;
};

Status LoadDocument(const std::string& path, Document* doc);

// Writes `model` to `out_path` (.glb or .gltf with a .bin beside it), through temporary files
// renamed into place, so a failure leaves no partial file. All buffers are merged into one
// (see CompactBuffers). Refuses to overwrite `input_path`.
// `fixup` may edit the JSON last (pack writes its extension objects this way: tinygltf
// would serialize an empty array as null).
using JsonFixup = std::function<void(nlohmann::ordered_json*)>;
Status SaveDocument(tinygltf::Model* model, const std::string& out_path,
                    const std::string& input_path, const JsonFixup& fixup = nullptr);

// Writes bytes to a temporary file beside `path` and renames it into place.
Status WriteFileAtomic(const std::string& path, const std::string& bytes);
// True if both paths name the same existing file (or are equal as strings).
bool SamePath(const std::string& a, const std::string& b);

// Accessor element geometry.
int ComponentCount(int type);      // TINYGLTF_TYPE_* -> 1..16, 0 if unknown
int ComponentSize(int component);  // TINYGLTF_COMPONENT_TYPE_* -> bytes, 0 if unknown

// Reads an accessor as floats (normalized integers are converted as glTF 2.0 section 3.11
// says; sparse substitution applied). `components` is the expected component count (3 for
// VEC3...), 0 accepts any. `what` names the use for the message ("meshes[0].primitives[1]
// POSITION"). Fails on NaN or infinity.
Status ReadFloats(const tinygltf::Model& model, int accessor, int components,
                  const std::string& what, std::vector<float>* out);
// Reads an index accessor (UNSIGNED_BYTE/SHORT/INT scalar) and checks every index < limit.
Status ReadIndices(const tinygltf::Model& model, int accessor, uint32_t limit,
                   const std::string& what, std::vector<uint32_t>* out);
// The accessor's element count after checking the index is in range.
Status AccessorCount(const tinygltf::Model& model, int accessor, const std::string& what,
                     size_t* count);

// Building blocks for writers. Each new buffer view gets its own buffer; SaveDocument merges.
int AddBufferView(tinygltf::Model* model, const void* data, size_t size, int target = 0);
// A float accessor; with data null it has no buffer view (zero-filled, extension-supplied).
// min/max are computed from `minmax_source` (count * components floats) when given.
int AddFloatAccessor(tinygltf::Model* model, const float* data, size_t count, int type,
                     const float* minmax_source = nullptr, int target = 0);
int AddIndexAccessor(tinygltf::Model* model, const std::vector<uint32_t>& values,
                     uint32_t max_value, int target);
// An index accessor of `count` elements with no buffer view: its values come from an
// extension (the CONNECTIVITY section, spec 3.2).
int AddIndexAccessorWithoutData(tinygltf::Model* model, size_t count, uint32_t max_value);
// A copy of accessor `accessor` with element i moved to new_from_old[i] (a permutation of
// its count), in a new tightly packed buffer view. Fails (returns -1) for a sparse accessor
// or one without a buffer view.
int PermutedAccessor(tinygltf::Model* model, int accessor, const std::vector<uint32_t>& new_from_old);

// Removes accessors and buffer views nothing refers to and merges all buffers into buffer 0
// (4-byte aligned views). `extra_views` / `extra_accessors` hold references from extension
// objects the model does not know (they are remapped in place).
void CompactBuffers(tinygltf::Model* model, std::vector<int*> extra_accessors,
                    std::vector<int*> extra_views);

// A short string for messages: "file: meshes[2] 'Sphere'".
std::string MeshName(const tinygltf::Model& model, int mesh);

}  // namespace mpgltf
