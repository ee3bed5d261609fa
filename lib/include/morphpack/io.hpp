// Frame-sequence input and output: a folder or list of OBJ / OFF files, one per frame.
#pragma once

#include <string>
#include <vector>

#include "morphpack/samples.hpp"  // MakeSampleSequence, declared here before it had its own header
#include "morphpack/types.hpp"

namespace morphpack {

// Sorts file names in natural order: "2.obj" before "10.obj", digits compared as numbers.
void NaturalSort(std::vector<std::string>* paths);
bool NaturalLess(const std::string& a, const std::string& b);

// Reads one OBJ or OFF file (by extension, case-insensitive). Polygons are split into a fan
// of triangles; faces with fewer than 3 vertices, indices out of range, NaN or infinite
// coordinates are errors naming the file and line.
Status ReadMeshFile(const std::string& path, std::vector<float>* positions,
                    std::vector<uint32_t>* triangles);

// Reads a sequence: `inputs` is either one folder (all .obj/.off files in it, natural
// order) or a list of files (natural order is applied to the list as given only if
// sort is true). Every frame must have the same vertex count and the same faces as the
// first; the error names the first frame that differs and how. frames [begin, end) selects
// a half-open range of the sorted frames (end = 0 means all).
Status ReadFrameSequence(const std::vector<std::string>& inputs, DynamicMesh* mesh,
                         uint32_t begin = 0, uint32_t end = 0, bool sort = true);

// Writes frame f as OBJ (or OFF, by extension).
Status WriteMeshFile(const std::string& path, const DynamicMesh& mesh, uint32_t frame);
// Writes every frame into a folder as prefix0000.obj ... (created if missing).
Status WriteFrameSequence(const std::string& folder, const DynamicMesh& mesh,
                          const std::string& prefix = "frame", const std::string& ext = ".obj");

// Point caches (.pc2, .mdd by extension): per-vertex positions for every frame, exported by
// DCC tools beside a rest mesh. Counts that disagree with the file's size, non-finite
// coordinates and unknown versions are errors naming the file and the field; nothing is
// allocated before the header has been checked against the file's size.
struct PointCache {
  uint32_t point_count = 0;
  uint32_t frame_count = 0;
  std::vector<float> positions;  // frame-major, 3 floats per point
  double fps = 0;                // from MDD frame times; 0 when the file does not say (PC2)
  double start = 0;              // PC2 start frame, MDD first frame time
};
bool IsPointCachePath(const std::string& path);
Status ReadPointCache(const std::string& path, PointCache* cache);
// A rest mesh (OBJ/OFF: its faces) animated by a point cache of the same vertex count;
// frames [begin, end) of the cache (end = 0: all). *fps (if given) receives the cache's rate.
Status ReadPointCacheSequence(const std::string& mesh_path, const std::string& cache_path, DynamicMesh* mesh,
                              uint32_t begin = 0, uint32_t end = 0, double* fps = nullptr);
// Writes every frame of `mesh` as a PC2 (start frame 0, one frame per sample) or an MDD
// (frame times g / fps seconds); atomically.
Status WritePointCache(const std::string& path, const DynamicMesh& mesh, double fps);

}  // namespace morphpack
