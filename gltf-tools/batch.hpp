// pack with many inputs and an output folder: one job per input, each a child `morphpack pack`
// process, so that one bad or crashing file never stops the others (README "Batches").
#pragma once

#include <string>
#include <vector>

namespace mpgltf {

struct BatchOptions {
  std::vector<std::string> inputs;     // each a .glb/.gltf or a folder of OBJ/OFF frames
  std::string out_dir;                 // created if missing
  unsigned jobs = 1;                   // children at once
  std::vector<std::string> pack_args;  // options given to every child (after IN -o OUT)
  bool json = false;                   // the summary on stdout as JSON
  bool quiet = false;                  // no progress lines
};

// Runs the batch; returns the exit status: 0 when every file packed, 1 when any failed,
// 2 for a usage error (two inputs that would write the same output, an unusable folder).
int RunPackBatch(const BatchOptions& options);

}  // namespace mpgltf
