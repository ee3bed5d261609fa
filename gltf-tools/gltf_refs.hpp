// Every index of a glTF that points at another object, checked before anything uses it: pack
// passes through what it does not compress, and an index that points nowhere would pass into
// the output too (glTF 2.0 section 5: each glTFid MUST be an index of the named array).
#pragma once

#include "gltf_model.hpp"

namespace mpgltf {

// The first reference out of range, as "path: meshes[0].primitives[0].attributes.POSITION:
// accessor 7 does not exist (2 accessors)"; OK when every index points at an object.
Status CheckReferences(const tinygltf::Model& model, const std::string& path);

}  // namespace mpgltf
